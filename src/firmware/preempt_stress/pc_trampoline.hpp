// The stress interrupt's vector entry: takes the interrupted PC from the hardware's exception
// frame (its seventh word; the task runs on MSP, and with the FPU context the frame only grows
// above that word) before anything is pushed, then calls rwtacho_stress_onInterrupt. Thumb-1
// instructions only, so the same entry serves ARMv6-M and ARMv7-M; the pop into pc with the
// EXC_RETURN value in lr is the exception return.
#pragma once

#define RWTACHO_STRESS_VECTOR(name)               \
  extern "C" void name();                         \
  extern "C" __attribute__((naked)) void name() { \
    __asm volatile(                               \
        "mrs r0, msp\n\t"                         \
        "ldr r0, [r0, #24]\n\t"                   \
        "push {r4, lr}\n\t"                       \
        "bl rwtacho_stress_onInterrupt\n\t"       \
        "pop {r4, pc}\n\t");                      \
  }
