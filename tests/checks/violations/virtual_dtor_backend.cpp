// Violation (check_symbols on a cross target): an interface with a public virtual destructor and
// a backend in a function-local static (issue 8 item 6: the HAL and platform/stub before the
// fix). The deleting destructor needs operator delete; the static's destructor is registered with
// __aeabi_atexit / __cxa_atexit and __dso_handle.
#include <cstdint>

namespace violation {
class Interface {
 public:
  virtual ~Interface() = default;
  virtual std::uint32_t value() const = 0;
};
class Backend final : public Interface {
 public:
  std::uint32_t value() const override { return 1U; }
};
Interface& backend();
Interface& backend() {
  static Backend b;
  return b;
}
}  // namespace violation
