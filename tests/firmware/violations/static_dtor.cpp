// Violation in a firmware image: a function-local static with a destructor. Its first use
// registers the destructor (__aeabi_atexit -> __cxa_atexit, with __dso_handle, defined here as a
// hosted crtbegin would): a flight image never exits, and must not carry that machinery.
extern "C" {
void* __dso_handle = nullptr;  // NOLINT: the hosted runtime's symbol, for the link to succeed
}

struct Logger {
  int lines = 0;
  ~Logger() { lines = -1; }
};

int countLine();
int countLine() {
  static Logger logger;
  return ++logger.lines;
}
