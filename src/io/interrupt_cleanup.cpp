#include "rwtacho/io/interrupt_cleanup.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <initializer_list>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

namespace rwtacho::io {

namespace {

constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;

struct Slot {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 holds a path
  bool directory = false;
  char path[kPathMax];
};
Slot slots[kSlots];

// The handshake between the windows and a handler on another thread (sequentially consistent):
// either a window's increment comes first and the handler waits for it, or the handler's flag does
// and the window sees it and creates nothing.
std::atomic<int> openWindows{0};
std::atomic<bool> handlerStarted{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the handler needs lock-free atomics");

// Windows this thread has open: a nested window is admitted by the outer one (a handler that
// started meanwhile is waiting for it), only the outermost one checks handlerStarted.
thread_local int admittedWindows = 0;

// The process that installed the handlers: a child forked from it (the plots' gnuplot, before its
// exec) inherits them and the table, but the temporaries are not its own to remove.
pid_t ownerPid = 0;

void (*testHook)(CleanupPoint) = nullptr;

void sleepOneMillisecond() {
  timespec t{0, 1000000L};
  ::nanosleep(&t, nullptr);
}

// Empties a staging directory (one level, as StagedDirectory makes it) and removes it, with
// system calls only (opendir allocates). Several passes: removing entries while reading them may
// skip some, and a plotting child may still be adding files.
void removeDirectory(const char* path) {
  for (int pass = 0; pass < 8; ++pass) {
    const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
      return;
    }
    alignas(8) char buf[4096];
    for (int block = 0; block < 256; ++block) {
      const ssize_t n = ::getdents64(fd, buf, sizeof buf);
      if (n <= 0) {
        break;
      }
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const dirent64*>(buf + at);
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) {
          ::unlinkat(fd, e->d_name, 0);
        }
        at += e->d_reclen;
      }
    }
    ::close(fd);
    if (::rmdir(path) == 0 || errno == ENOENT) {
      return;
    }
  }
}

extern "C" void onInterrupt(int sig) {
  const int savedErrno = errno;
  const bool owner = ::getpid() == ownerPid;
  handlerStarted.store(true, std::memory_order_seq_cst);
  // a window on this thread cannot be open (it blocks the signal); one on another thread closes soon
  for (int i = 0; owner && i < 2000 && openWindows.load(std::memory_order_seq_cst) != 0; ++i) {
    sleepOneMillisecond();
  }
  for (Slot& s : slots) {
    if (!owner || s.state.load(std::memory_order_acquire) != 2) {
      continue;
    }
    if (s.directory) {
      removeDirectory(s.path);
    } else {
      ::unlink(s.path);
    }
  }
  errno = savedErrno;
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

sigset_t interruptSignals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  return s;
}

int claimSlot(const char* path, bool directory) {
  if (std::strlen(path) >= kPathMax) {
    return -1;
  }
  const CleanupWindow window;
  if (!window.open()) {
    return -1;
  }
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      cleanupTestPoint(CleanupPoint::kFilling);
      std::strcpy(slots[i].path, path);
      slots[i].directory = directory;
      slots[i].state.store(2, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

}  // namespace

void removeTemporariesOnInterrupt() {
  ownerPid = ::getpid();
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sa.sa_mask = interruptSignals();
  for (const int sig : {SIGINT, SIGTERM}) {
    struct sigaction old {};
    // a caller that ignores the signal (nohup, a background job's SIGINT) keeps ignoring it
    if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) {
      continue;
    }
    ::sigaction(sig, &sa, nullptr);
  }
}

CleanupWindow::CleanupWindow() {
  const sigset_t block = interruptSignals();
  ::pthread_sigmask(SIG_BLOCK, &block, &saved_);
  openWindows.fetch_add(1, std::memory_order_seq_cst);
  open_ = admittedWindows > 0 || !handlerStarted.load(std::memory_order_seq_cst);
  admittedWindows += open_ ? 1 : 0;
}

CleanupWindow::~CleanupWindow() {
  admittedWindows -= open_ ? 1 : 0;
  openWindows.fetch_sub(1, std::memory_order_seq_cst);
  ::pthread_sigmask(SIG_SETMASK, &saved_, nullptr);  // a signal that came meanwhile arrives here
}

int registerTemporary(const char* path) { return claimSlot(path, false); }

int registerTemporaryDirectory(const char* path) { return claimSlot(path, true); }

void unregisterTemporary(int slot) {
  if (slot >= 0 && slot < kSlots) {
    slots[slot].state.store(0, std::memory_order_release);
  }
}

void setCleanupTestHook(void (*hook)(CleanupPoint)) { testHook = hook; }

void cleanupTestPoint(CleanupPoint point) {
  if (testHook != nullptr) {
    testHook(point);
  }
}

}  // namespace rwtacho::io
