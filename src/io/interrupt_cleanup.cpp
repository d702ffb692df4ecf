#include "rwtacho/io/interrupt_cleanup.hpp"

#include <atomic>
#include <cstddef>
#include <cstring>
#include <initializer_list>
#include <signal.h>
#include <unistd.h>

namespace rwtacho::io {

namespace {

constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
  char path[kPathMax];
};
Slot slots[kSlots];

extern "C" void onInterrupt(int sig) {
  for (Slot& s : slots) {
    if (s.state.load(std::memory_order_acquire) == 2) {
      ::unlink(s.path);
    }
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void removeTemporariesOnInterrupt() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    // a caller that ignores the signal (nohup, a background job's SIGINT) keeps ignoring it
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) {
      continue;
    }
    ::sigaction(sig, &sa, nullptr);
  }
}

int registerTemporary(const char* path) {
  if (std::strlen(path) >= kPathMax) {
    return -1;
  }
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::strcpy(slots[i].path, path);
      slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot >= 0 && slot < kSlots) {
    slots[slot].state.store(0, std::memory_order_release);
  }
}

}  // namespace rwtacho::io
