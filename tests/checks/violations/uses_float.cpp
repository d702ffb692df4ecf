// Violation: floating point in flight code (an integer-only core must never touch an FPU).
// No includes, so that the same file also cross-compiles for a bare Cortex-M0 (soft float),
// where the compiler turns it into __aeabi_i2f/__aeabi_fmul/__aeabi_f2iz calls.
int scaleByOneAndAHalf(int x);
int scaleByOneAndAHalf(int x) { return static_cast<int>(static_cast<float>(x) * 1.5F); }
