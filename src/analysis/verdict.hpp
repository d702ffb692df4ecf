// The diagnosis's verdict in words (diagnose.cpp), from its result: explained or not, by what,
// and where the residual lives when nothing explains it.
#pragma once

#include "rwtacho/analysis/diagnose.hpp"

namespace rwtacho::analysis {

/// A jitter whose angle sigma exceeds this fraction of a pulse spacing gets a caution in the verdict
/// (a tacho pickup or an OBC timer is usually far better; the tutorial's stand-in is 0.3). A caution
/// only: a true jitter can be this large (2 ms of edge jitter at 613 rpm, P 24, is 0.49), and the
/// sigma alone cannot tell a true one from a stand-in.
inline constexpr double kImplausibleJitterSpacings = 0.2;
/// The failure counts as explained when the final excess (nats per sample above the noise floor)
/// is at most this fraction of the initial one, or at most kExplainedExcessNats.
inline constexpr double kExplainedExcessFraction = 0.1;
inline constexpr double kExplainedExcessNats = 0.01;

/// Fills out.verdict, out.explained and out.jitterCaution from the rest of out (its steps, its
/// initial and final figures, LOCATE on what is left). `opt` is the run's options.
void wordVerdict(const AnalyzeOptions& opt, AnalysisResult& out);

}  // namespace rwtacho::analysis
