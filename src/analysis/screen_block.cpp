#include "screen_block.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "diagnosis_figures.hpp"

namespace rwtacho::analysis {

std::size_t screenBlockStart(const Evaluation& ev, std::size_t from, std::size_t span, std::size_t size) {
  const std::size_t centre = from + (span - std::min(size, span)) / 2;
  if (size >= span || ev.nll.size() < from + span) {
    return centre;
  }
  const bool entropy = ev.entropy.size() == ev.nll.size();
  std::vector<double> cum(span + 1, 0.0);
  std::vector<std::size_t> outside(span + 1, 0);
  for (std::size_t i = 0; i < span; ++i) {
    const double x = ev.nll[from + i] - (entropy ? ev.entropy[from + i] : 0.0);
    cum[i + 1] = cum[i] + x;
    outside[i + 1] = outside[i] + (ev.nll[from + i] > std::log(kOutsideOdds) ? 1U : 0U);
  }
  auto fails = [&](std::size_t a) {
    const double d = static_cast<double>(size);
    return (cum[a + size] - cum[a]) / d > kFailureExcessNats ||
           static_cast<double>(outside[a + size] - outside[a]) / d > kFailureOutsideFraction;
  };
  if (fails(centre - from)) {
    return centre;
  }
  std::size_t best = centre - from;
  for (std::size_t a = 0; a + size <= span; ++a) {
    if (cum[a + size] - cum[a] > cum[best + size] - cum[best]) {
      best = a;
    }
  }
  return from + best;
}

double scaleScreenedDeltaBic(double deltaBicScreen, int extraDof, std::size_t screenSamples, std::size_t n) {
  const double gainScreen =
      deltaBicScreen + extraDof * std::log(static_cast<double>(std::max<std::size_t>(screenSamples, 2)));
  return gainScreen * static_cast<double>(n) / static_cast<double>(screenSamples) -
         extraDof * std::log(static_cast<double>(std::max<std::size_t>(n, 2)));
}

}  // namespace rwtacho::analysis
