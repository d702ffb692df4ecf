// Whether a screened candidate's gain on the screen block is evidence for it (refit_evidence.hpp).
#include "refit_evidence.hpp"

#include <algorithm>
#include <cmath>

#include "rwtacho/analysis/structure_test.hpp"

namespace rwtacho::analysis {

double blockGainPValue(double deltaBicBlock, int extraDof, std::size_t blockSamples) {
  const double lnB = std::log(static_cast<double>(std::max<std::size_t>(blockSamples, 2)));
  const double lr = deltaBicBlock + extraDof * lnB;  // 2 G
  if (extraDof <= 0) {
    return lr > 0.0 ? 0.0 : 1.0;
  }
  return chiSquareSurvival(lr, extraDof);
}

bool blockGainIsEvidence(double deltaBicBlock, int extraDof, std::size_t blockSamples) {
  return blockGainPValue(deltaBicBlock, extraDof, blockSamples) < kRefitEvidenceP;
}

}  // namespace rwtacho::analysis
