// rwtacho analyze's run-time settings from the environment and the terminal (analyze_env.hpp).
#include "analyze_env.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace rwtacho::cli {

namespace {
constexpr unsigned long kMaxThreads = 1024;  // more threads than candidates is pointless anyway
bool gDrawn = false;                         // a progress line is on the terminal
}  // namespace

std::string parseThreads(const char* text, unsigned& threads) {
  threads = 0;
  if (text == nullptr || *text == '\0') {
    return "";
  }
  errno = 0;
  char* end = nullptr;
  const unsigned long v = std::strtoul(text, &end, 10);
  if (errno != 0 || end == text || *end != '\0' || text[0] == '-' || v < 1 || v > kMaxThreads) {
    return std::string("RWTACHO_THREADS must be a whole number 1..") + std::to_string(kMaxThreads) + " (got '" + text +
           "')";
  }
  threads = static_cast<unsigned>(v);
  return "";
}

std::string progressLine(const analysis::Progress& p) {
  char buf[256];
  std::string s = "rwtacho analyze: " + p.phase;
  if (p.total > 0) {
    std::snprintf(buf, sizeof buf, " %zu/%zu", p.done, p.total);
    s += buf;
  }
  if (!p.candidate.empty()) {
    s += " (" + p.candidate + ")";
  }
  std::snprintf(buf, sizeof buf, ", %.0f s", p.elapsedSec);
  s += buf;
  if (p.phaseLeftSec >= 0.0) {
    std::snprintf(buf, sizeof buf, ", about %.0f s left in this phase", std::ceil(p.phaseLeftSec));
    s += buf;
  }
  return s;
}

void endProgress() {
  if (gDrawn) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    gDrawn = false;
  }
}

std::string applyAnalyzeEnvironment(analysis::AnalyzeOptions& opt) {
  std::string err = parseThreads(std::getenv("RWTACHO_THREADS"), opt.threads);
  if (!err.empty()) {
    return err;
  }
  const char* timing = std::getenv("RWTACHO_TIMING");
  opt.timing = timing != nullptr && *timing != '\0' && std::strcmp(timing, "0") != 0;
  if (isatty(STDERR_FILENO) == 1 && !opt.timing) {
    opt.progress = [](const analysis::Progress& p) {
      std::fprintf(stderr, "\r\033[K%s", progressLine(p).c_str());
      std::fflush(stderr);
      gDrawn = true;
    };
  }
  return "";
}

}  // namespace rwtacho::cli
