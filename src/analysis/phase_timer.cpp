#include "phase_timer.hpp"

#include <cstdio>

namespace rwtacho::analysis {

double PhaseTimer::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void PhaseTimer::mark(const char* what) {
  if (opt_.timing) {
    const auto t = std::chrono::steady_clock::now();
    std::fprintf(stderr, "timing: %-28s %8.3f s\n", what, std::chrono::duration<double>(t - t0_).count());
    t0_ = t;
  }
}

void PhaseTimer::report(const std::string& phase, const std::string& candidate, std::size_t done, std::size_t total,
                        double phaseStartSec) {
  if (!opt_.progress) {
    return;
  }
  Progress p;
  p.phase = phase;
  p.candidate = candidate;
  p.done = done;
  p.total = total;
  p.elapsedSec = elapsed();
  if (done > 0 && total >= done) {
    // the candidates so far took this long each; the rest run on the same threads
    p.phaseLeftSec = (p.elapsedSec - phaseStartSec) / static_cast<double>(done) * static_cast<double>(total - done);
  }
  const std::lock_guard<std::mutex> g(lock_);
  opt_.progress(p);
}

}  // namespace rwtacho::analysis
