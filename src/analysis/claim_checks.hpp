// A candidate's own claims tested against the log before it is accepted (diagnose.cpp's step):
// a slip channel or a jitter that calls the failure random must leave what is random.
#pragma once

#include <cstddef>
#include <string>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/engine.hpp"
#include "rwtacho/analysis/structure_test.hpp"

namespace rwtacho::analysis {

/// The claim checks leave out this many worst samples (glitches are not a pattern).
inline constexpr std::size_t kClaimCheckLeftOut = 10;
/// The slip tests need at least this many slips on the path to say where they fall.
inline constexpr double kClaimCheckLeastSlips = 5.0;
/// The claim checks' time breakdown: this many equal bins over the log.
inline constexpr int kClaimCheckTimeBins = 20;

/// A structure test's figures in words: "chi-square X on K dof, p = Y".
std::string structureFigure(const StructureTest& t);

/// Tests the claims of the last term of `eng` (its model with the candidate added, fitted) against
/// the log: ev is that model's evaluation (the slips on its most likely path, the error it leaves;
/// re-evaluated with the entropy when a jitter's claim needs it). Fills c.claimCheck with the
/// figures and c.contradicted when a claim fails; a term that makes no claim (claimKind) is left
/// as it is.
void checkClaims(Engine& eng, Evaluation& ev, Candidate& c);

}  // namespace rwtacho::analysis
