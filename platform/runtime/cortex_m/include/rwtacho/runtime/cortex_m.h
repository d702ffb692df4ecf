/* The bare-metal Cortex-M runtime's hooks (platform/runtime/cortex_m): what a board or a test
 * image may provide. C linkage, callable from C and C++. */
#ifndef RWTACHO_RUNTIME_CORTEX_M_H
#define RWTACHO_RUNTIME_CORTEX_M_H

#ifdef __cplusplus
extern "C" {
#endif

/** Fills argv[0..n) (at most maxArgs) with the program's arguments and returns n. Weak default:
 *  none. semihosting.c: the command line QEMU or the debugger supplies. */
int rwtacho_board_args(char** argv, int maxArgs);

/** Ends the program with `status` (main's result). Weak default: sleeps forever (a flight image
 *  never returns from main). semihosting.c: tells QEMU or the debugger, which exits with it. */
__attribute__((noreturn)) void rwtacho_board_exit(int status);

/** Board interrupt handlers are named IrqN_Handler (N = external interrupt number). */

#ifdef __cplusplus
}
#endif

#endif
