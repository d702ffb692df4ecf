// Violation in a firmware image: double arithmetic. The Cortex-M4F's FPU is single precision, so
// the compiler calls the soft-float helpers (__aeabi_i2d, __aeabi_dmul, __aeabi_d2iz): the image
// then contains them. (The flight flags' -mgeneral-regs-only makes any float a compile error; this
// source is compiled without it, to show the image check catching what got past the compiler.)
int scaleByOneAndAHalf(int x);
int scaleByOneAndAHalf(int x) { return static_cast<int>(static_cast<double>(x) * 1.5); }
