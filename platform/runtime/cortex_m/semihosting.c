/* Arm semihosting (a debugger's or QEMU's channel to the host: BKPT 0xAB with the operation in r0
 * and a parameter block in r1). Only for images that run under QEMU or a debugger: on a board
 * without one, BKPT faults. Provides the runtime's argument and exit hooks; the test suite's
 * console output goes through newlib's rdimon library, which uses the same channel.
 */
#include <stdint.h>

#include "rwtacho/runtime/cortex_m.h"

enum {
  kSysGetCmdline = 0x15,
  kSysExitExtended = 0x20,
  kAdpStoppedApplicationExit = 0x20026,
};

static int semihost(int op, void* block) {
  register int r0 __asm("r0") = op;
  register void* r1 __asm("r1") = block;
  __asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

static char gCmdline[512];

int rwtacho_board_args(char** argv, int maxArgs) {
  struct {
    char* buf;
    int len;
  } block = {gCmdline, (int)sizeof gCmdline - 1};
  if (semihost(kSysGetCmdline, &block) != 0 || block.len <= 0) {
    return 0;
  }
  gCmdline[block.len] = '\0';
  int argc = 0;
  int inWord = 0;
  for (int i = 0; i < block.len && argc < maxArgs; ++i) {
    if (gCmdline[i] == ' ') {
      gCmdline[i] = '\0';
      inWord = 0;
    } else if (!inWord) {
      argv[argc++] = &gCmdline[i];
      inWord = 1;
    }
  }
  argv[argc] = 0;
  return argc;
}

void rwtacho_board_exit(int status) {
  struct {
    uint32_t reason;
    uint32_t code;
  } block = {kAdpStoppedApplicationExit, (uint32_t)status};
  for (;;) {
    (void)semihost(kSysExitExtended, &block);
  }
}
