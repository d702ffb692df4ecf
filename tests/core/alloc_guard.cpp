// Allocation guard: proves that the flight core's entry points never touch the heap.
//
// This binary replaces malloc/calloc/realloc/free/aligned_alloc/posix_memalign and every global
// operator new/delete with versions that count while the guard is armed (glibc lets a program
// interpose its allocator; the real work is forwarded to __libc_*). It then arms the guard and
// drives configure(), step() (every path: normal, overrun, duplicate, torn, long gap, implausible,
// external reference, bad configuration), ISR_onEdge, ISR_onEdgeCaptured, ISR_onTick and
// TickLatch::read() with both sync policies. Any allocation or free while armed fails the run.
//
// Not CppUTest: its memory-leak detector replaces operator new itself. The guard first proves
// that its hooks are live (a deliberate allocation while armed must be counted), and
// `--inject-allocating-estimator` runs the same scenario with an estimator that allocates inside
// step() and succeeds only if the guard catches it (ctest core_alloc_guard_detects_allocation):
// a crash or a silent pass of that run fails the test.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/core/speed_task_impl.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
volatile bool gArmed = false;
volatile std::uint32_t gAllocs = 0U;
volatile std::uint32_t gFrees = 0U;
void noteAlloc() {
  if (gArmed) {
    gAllocs = gAllocs + 1U;
  }
}
void noteFree(const void* p) {
  if (gArmed && p != nullptr) {
    gFrees = gFrees + 1U;
  }
}
}  // namespace

// ---- the C allocator --------------------------------------------------------------------------
extern "C" {
void* malloc(std::size_t size) {
  noteAlloc();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  noteAlloc();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  noteAlloc();
  return __libc_realloc(p, size);
}
void free(void* p) {
  noteFree(p);
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  noteAlloc();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  noteAlloc();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  noteAlloc();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return 12;  // ENOMEM
  }
  *out = p;
  return 0;
}
}

// ---- the C++ allocator ------------------------------------------------------------------------
namespace {
void* allocOrDie(std::size_t size) {
  noteAlloc();
  void* p = __libc_malloc(size == 0U ? 1U : size);
  if (p == nullptr) {
    std::fputs("alloc_guard: out of memory\n", stderr);
    std::abort();
  }
  return p;
}
void* alignedOrDie(std::size_t size, std::align_val_t al) {
  noteAlloc();
  void* p = __libc_memalign(static_cast<std::size_t>(al), size == 0U ? 1U : size);
  if (p == nullptr) {
    std::abort();
  }
  return p;
}
void release(void* p) {
  noteFree(p);
  __libc_free(p);
}
}  // namespace

void* operator new(std::size_t size) { return allocOrDie(size); }
void* operator new[](std::size_t size) { return allocOrDie(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return allocOrDie(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return allocOrDie(size); }
void* operator new(std::size_t size, std::align_val_t al) { return alignedOrDie(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return alignedOrDie(size, al); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }
void operator delete(void* p, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { release(p); }

namespace {

using namespace rwtacho::core;  // NOLINT(google-build-using-namespace): a test driver

/// The guard's own canary: an estimator that allocates in update() (what a careless
/// std::vector-based window would do).
class AllocatingEstimator {
 public:
  void configure(const EstimatorConfig& c) { inner_.configure(c); }
  void restart() { inner_.restart(); }
  void update(std::uint32_t count, std::uint16_t periods) {
    void* volatile p = ::operator new(16U);
    ::operator delete(p);
    inner_.update(count, periods);
  }
  Reference reference() const { return inner_.reference(); }
  std::uint64_t sumCounts() const { return inner_.sumCounts(); }
  std::uint32_t sumPeriods() const { return inner_.sumPeriods(); }
  std::uint16_t fill() const { return inner_.fill(); }
  bool full() const { return inner_.full(); }

 private:
  MovingAverageEstimator<cfg::kMaxWindow> inner_;
};

struct NoOpCs {
  class Guard {
   public:
    Guard() = default;
  };
};

template <typename Sync>
void driveIsrSide(std::uint32_t rounds) {
  static PulseCounter<Sync> counter;
  static TickLatch<Sync> latch;
  for (std::uint32_t i = 0U; i < rounds; ++i) {
    counter.ISR_onEdge();
    counter.ISR_onEdgeCaptured(i);
    latch.ISR_onTick(counter.ISR_total());
    (void)counter.total();
    (void)latch.read();
    (void)counter.lastCapture();
  }
}

template <typename Estimator>
void driveTask(SpeedTask<Estimator>& task) {
  TachoConfig bad = defaultConfig();
  bad.pulsesPerRev = 0U;
  (void)task.configure(bad);
  (void)task.step(TickSample{1U, 0U, true});  // not configured

  TachoConfig c = defaultConfig();
  c.persistSamples = 2U;
  (void)task.configure(c);
  std::uint32_t seq = 10U;
  std::uint32_t raw = 0xFFFFFF00U;  // wraps during the run
  (void)task.step(TickSample{seq, raw, true});
  for (std::uint32_t n = 0U; n < 300U; ++n) {
    const std::uint32_t span = (n % 37U == 5U) ? 3U : ((n % 101U == 50U) ? 40U : 1U);
    seq += span;
    raw += 30U * span + (n % 3U);
    if (n % 53U == 7U) {
      (void)task.step(TickSample{seq, raw ^ 0xFFU, false});  // torn
      continue;
    }
    if (n % 71U == 3U) {
      raw += 5000U;  // implausible burst
    }
    if (n % 89U == 11U) {
      raw += 1U;  // out of band
    }
    (void)task.step(TickSample{seq, raw, true});
    if (n % 41U == 0U) {
      (void)task.step(TickSample{seq, raw, true});  // duplicate
    }
  }
  c.referenceSource = ReferenceSource::External;
  c.counterWidthBits = 16U;
  (void)task.configure(c);
  task.setExternalReference(rwtacho::fx::RpmQ16::fromInt(1000), rwtacho::fx::RpmQ16::fromInt(10));
  for (std::uint32_t n = 0U; n < 50U; ++n) {
    seq += 1U;
    raw += 30U;
    (void)task.step(TickSample{seq, raw & 0xFFFFU, true});
  }
  task.clearExternalReference();
  (void)task.step(TickSample{seq + 1U, (raw + 30U) & 0xFFFFU, true});
}

using AllocFn = void* (*)(std::size_t);
using FreeFn = void (*)(void*);
void* callNew(std::size_t n) { return ::operator new(n); }
void callDelete(void* p) { ::operator delete(p); }
AllocFn volatile gNew = &callNew;
FreeFn volatile gDelete = &callDelete;
AllocFn volatile gMalloc = &malloc;
FreeFn volatile gFree = &free;

bool hooksAreLive() {
  gAllocs = 0U;
  gFrees = 0U;
  gArmed = true;
  void* a = gNew(8U);
  gDelete(a);
  void* b = gMalloc(8U);
  gFree(b);
  gArmed = false;
  return gAllocs == 2U && gFrees == 2U;
}

}  // namespace

int main(int argc, char** argv) {
  const bool inject = argc > 1 && std::strcmp(argv[1], "--inject-allocating-estimator") == 0;
  if (!hooksAreLive()) {
    std::fprintf(stderr, "alloc_guard: FAIL: the counting allocator is not in effect (allocs %u frees %u)\n",
                 static_cast<unsigned>(gAllocs), static_cast<unsigned>(gFrees));
    return 2;
  }
  // objects exist before the guard is armed (static storage, as on the target)
  static SpeedTask<> task;
  static SpeedTask<AllocatingEstimator> allocatingTask;

  gAllocs = 0U;
  gFrees = 0U;
  gArmed = true;
  driveIsrSide<AtomicSync>(1000U);
  driveIsrSide<CriticalSectionSync<NoOpCs>>(1000U);
  if (inject) {
    driveTask(allocatingTask);
  } else {
    driveTask(task);
  }
  gArmed = false;

  const unsigned allocs = gAllocs;
  const unsigned frees = gFrees;
  if (inject) {
    // The negative test: the guard must have seen the estimator's allocations inside step().
    if (allocs == 0U) {
      std::fprintf(stderr, "alloc_guard: FAIL: an allocating estimator inside step() was NOT detected\n");
      return 1;
    }
    std::printf("alloc_guard: OK: the guard detects heap use inside step(): %u allocations, %u frees\n", allocs, frees);
    return 0;
  }
  if (allocs != 0U || frees != 0U) {
    std::fprintf(stderr,
                 "alloc_guard: FAIL: the flight core used the heap: %u allocations, %u frees inside "
                 "configure/step/ISR_onEdge/ISR_onTick\n",
                 allocs, frees);
    return 1;
  }
  std::printf(
      "alloc_guard: OK: no heap use in configure/step/ISR_onEdge/ISR_onEdgeCaptured/ISR_onTick/read "
      "(AtomicSync and CriticalSectionSync)\n");
  return 0;
}
