// Violation in a firmware image: an exception (compiled with -fexceptions -frtti, past the flight
// flags): the image then holds the unwinder, __cxa_throw and the thrown type's typeinfo (and the
// exception globals' destructor registration, whose __dso_handle a hosted crtbegin would define).
extern "C" {
void* __dso_handle = nullptr;  // NOLINT: the hosted runtime's symbol, for the link to succeed
}

int failLoudly(int x);
int failLoudly(int x) {
  if (x < 0) {
    throw x;
  }
  return x;
}
