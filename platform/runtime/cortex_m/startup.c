/* Cortex-M reset and vector table, shared by every bare-metal image of the project (the board
 * platforms' firmware and the core's test suite on emulated Cortex-M3/M4/M0).
 *
 * Reset_Handler copies .data from flash to RAM (newlib's rdimon crt0 does not), zeroes .bss, runs
 * the C++ constructors, calls main(argc, argv) and hands its result to rwtacho_board_exit().
 * argv comes from rwtacho_board_args() (weak: none; semihosting.c supplies the debugger's or
 * QEMU's command line). Faults end the run through rwtacho_board_exit(0x7f), so an emulated
 * crash ends QEMU with a non-zero status instead of hanging. Written in C: C++ may not call main.
 */
#include <stdint.h>

#include "rwtacho/runtime/cortex_m.h"

extern uint32_t __data_load[];
extern uint32_t __data_start[];
extern uint32_t __data_end[];
extern uint32_t __bss_start[];
extern uint32_t __bss_end[];
extern uint32_t __stack_top[];
extern void (*__preinit_array_start[])(void);
extern void (*__preinit_array_end[])(void);
extern void (*__init_array_start[])(void);
extern void (*__init_array_end[])(void);

int main(int argc, char** argv);
void Reset_Handler(void);
void Default_Handler(void);
void Fault_Handler(void);
void _init(void);
void _fini(void);

/* newlib's __libc_init_array/__libc_fini_array call these (crti.o is not linked: -nostartfiles) */
void _init(void) {}
void _fini(void) {}

enum { kMaxArgs = 16 };

__attribute__((weak)) int rwtacho_board_args(char** argv, int maxArgs) {
  (void)argv;
  (void)maxArgs;
  return 0;
}

__attribute__((weak, noreturn)) void rwtacho_board_exit(int status) {
  (void)status;
  for (;;) {
    __asm volatile("wfi");
  }
}

void Reset_Handler(void) {
#if defined(__ARM_FP)
  /* hard-float ABI (Cortex-M4F): the FPU is off at reset; grant CP10/CP11 full access (CPACR) */
  *(volatile uint32_t*)0xE000ED88U |= 0xFU << 20;
  __asm volatile("dsb\n\tisb" ::: "memory");
#endif
  const uint32_t* src = __data_load;
  for (uint32_t* dst = __data_start; dst < __data_end; ++dst, ++src) {
    *dst = *src;
  }
  for (uint32_t* dst = __bss_start; dst < __bss_end; ++dst) {
    *dst = 0U;
  }
  for (void (**f)(void) = __preinit_array_start; f < __preinit_array_end; ++f) {
    (*f)();
  }
  for (void (**f)(void) = __init_array_start; f < __init_array_end; ++f) {
    (*f)();
  }
  static char* argv[kMaxArgs + 1];
  const int argc = rwtacho_board_args(argv, kMaxArgs);
  rwtacho_board_exit(main(argc, argv));
}

void Default_Handler(void) { rwtacho_board_exit(0x7e); }
void Fault_Handler(void) { rwtacho_board_exit(0x7f); }

#define RWTACHO_WEAK_HANDLER(name) void name(void) __attribute__((weak, alias("Default_Handler")))
RWTACHO_WEAK_HANDLER(NMI_Handler);
RWTACHO_WEAK_HANDLER(SVC_Handler);
RWTACHO_WEAK_HANDLER(PendSV_Handler);
RWTACHO_WEAK_HANDLER(SysTick_Handler);
#define RWTACHO_IRQ(n) RWTACHO_WEAK_HANDLER(Irq##n##_Handler)
RWTACHO_IRQ(0);
RWTACHO_IRQ(1);
RWTACHO_IRQ(2);
RWTACHO_IRQ(3);
RWTACHO_IRQ(4);
RWTACHO_IRQ(5);
RWTACHO_IRQ(6);
RWTACHO_IRQ(7);
RWTACHO_IRQ(8);
RWTACHO_IRQ(9);
RWTACHO_IRQ(10);
RWTACHO_IRQ(11);
RWTACHO_IRQ(12);
RWTACHO_IRQ(13);
RWTACHO_IRQ(14);
RWTACHO_IRQ(15);
RWTACHO_IRQ(16);
RWTACHO_IRQ(17);
RWTACHO_IRQ(18);
RWTACHO_IRQ(19);
RWTACHO_IRQ(20);
RWTACHO_IRQ(21);
RWTACHO_IRQ(22);
RWTACHO_IRQ(23);
RWTACHO_IRQ(24);
RWTACHO_IRQ(25);
RWTACHO_IRQ(26);
RWTACHO_IRQ(27);
RWTACHO_IRQ(28);
RWTACHO_IRQ(29);
RWTACHO_IRQ(30);
RWTACHO_IRQ(31);

typedef void (*Vector)(void);
/* ARMv6-M/ARMv7-M vector table: initial SP, 15 system exceptions, 32 external interrupts. */
__attribute__((section(".vectors"), used)) static const Vector kVectors[16 + 32] = {
    (Vector)__stack_top,
    Reset_Handler,
    NMI_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    Fault_Handler,
    0,
    0,
    0,
    0,
    SVC_Handler,
    0,
    0,
    PendSV_Handler,
    SysTick_Handler,
    Irq0_Handler,
    Irq1_Handler,
    Irq2_Handler,
    Irq3_Handler,
    Irq4_Handler,
    Irq5_Handler,
    Irq6_Handler,
    Irq7_Handler,
    Irq8_Handler,
    Irq9_Handler,
    Irq10_Handler,
    Irq11_Handler,
    Irq12_Handler,
    Irq13_Handler,
    Irq14_Handler,
    Irq15_Handler,
    Irq16_Handler,
    Irq17_Handler,
    Irq18_Handler,
    Irq19_Handler,
    Irq20_Handler,
    Irq21_Handler,
    Irq22_Handler,
    Irq23_Handler,
    Irq24_Handler,
    Irq25_Handler,
    Irq26_Handler,
    Irq27_Handler,
    Irq28_Handler,
    Irq29_Handler,
    Irq30_Handler,
    Irq31_Handler,
};
