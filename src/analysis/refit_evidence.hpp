// Whether a screened candidate's gain on the screen block is evidence for it, so that it is worth
// a refit on the whole log (diagnose.cpp): the likelihood-ratio test of the block's fit.
#pragma once

#include <cstddef>

namespace rwtacho::analysis {

/// Level of the test: the claim checks' level (kStructurePValue).
inline constexpr double kRefitEvidenceP = 1e-3;

/// The p-value of a candidate's log-likelihood gain G on a block of `blockSamples` samples, given
/// as its delta BIC there (`deltaBicBlock` = 2 G - k ln B) and its extra parameters k: by Wilks'
/// theorem 2 G is chi-square with k degrees of freedom when the effect is absent (its parameters
/// nested in the model at their null values). A parameter whose null value is the edge of its range
/// (a loss rate 0, a dead time 0) makes the null distribution a mixture with half its mass at 0,
/// whose tail is half this one: this p-value is then at most twice the exact one. A candidate with
/// no extra parameter has nothing fitted to noise: p is 0 when it gains, else 1.
double blockGainPValue(double deltaBicBlock, int extraDof, std::size_t blockSamples);

/// True when that gain is evidence (p below kRefitEvidenceP). A candidate whose gain on the block
/// is not evidence gains there no more than fitting its parameters to noise does; scaled to the
/// whole log (its gain times N / B) that noise would look like a large delta BIC, so the diagnosis
/// does not refit it on the whole log for it.
bool blockGainIsEvidence(double deltaBicBlock, int extraDof, std::size_t blockSamples);

}  // namespace rwtacho::analysis
