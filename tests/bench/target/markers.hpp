// The two marker functions between which count_instructions.sh counts the instructions executed
// (by their addresses in the image): out of line and kept, so the span is exactly the code
// between the two calls. Defined here, not inline: each image has one translation unit that
// includes this (an inline, interposable definition made GCC move the step's argument set-up
// after measureBegin: 2 instructions more in the span).
#pragma once

extern "C" {
__attribute__((noinline, used)) void measureBegin();
__attribute__((noinline, used)) void measureEnd();
void measureBegin() { __asm volatile("" ::: "memory"); }
void measureEnd() { __asm volatile("" ::: "memory"); }
}
