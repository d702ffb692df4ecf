// The bound from a line's first samples that lets progressiveStart()'s ranking of the spectral
// speeds (initial_fits.cpp) rule a line out without its forward pass on the whole short block.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "emission.hpp"
#include "engine_impl.hpp"

namespace rwtacho::analysis {

/// The ranking first runs a score's forward pass on the first 16, then 32 samples of the short
/// block, and runs it on the whole block only when the bound from those cannot rule it out. A
/// sample nothing explains costs the pass only the log of the slip floor (about 7 nats): 8 samples
/// could not rule out a line against the 48th best of 64 samples (-78 nats on the test's jitter log)
inline constexpr std::size_t kRankPrefixSamples[] = {16, 32};

/// The straight trajectory u0 + nuPerSec (t - t0) laid on m's first m.nBoundaries boundaries, with
/// what the forward pass and Viterbi read derived from it: the emission both run on. With
/// keepTables, the model's slots and slip tables are the ones the last layLine() on m built: for a
/// run of lines between which neither the terms nor the logged counts change (a ranking's or a
/// scan's scores), where they are the same function of the same inputs (rebuildSlots() of the same
/// terms; prepareSlips() of those slots and counts: the rows it clears would be computed again bit
/// for bit). Not with a slip channel by pulse (its tables are prepared every time).
Emission layLine(Engine::Impl& m, const std::vector<std::unique_ptr<effects::ModelTerm>>& terms,
                 const Observations& obs, const std::vector<double>& offsets, double u0, double nuPerSec,
                 std::vector<double>& u, std::vector<double>& speed, bool keepTables = false);

/// The layLine() calls that rebuilt the slots and prepared the slip tables, since the program
/// started (for tests).
std::size_t lineTablePreparations();
/// Whether a run of scores on one engine (progressiveStart()'s ranking and its scans of speeds, in
/// initial_fits.cpp) keeps the slots and slip tables its first line laid (default on; off: every
/// line lays them, for the tests that check keeping them changes nothing).
void setScoreRunsKeepTables(bool on);

/// The most sample s of m can add to a forward pass's log-likelihood, for every s: the log of the
/// sum of its logged count's transition row (the previous states sum to 1 and no emission
/// probability exceeds 1), at least that of the forward pass's floor of a sample nothing explains
/// (kMinSum); restAfter[s] = the sum of these over samples s.. (restAfter has one entry more).
std::vector<double> restAfterSamples(Engine::Impl& m, double slipFloor);

/// An upper bound on the forward pass's log-likelihood of the line (u0, nuPerSec) on all of m's
/// boundaries, from a pass on the first prefixB only: the log-likelihood of the samples at
/// boundaries before the last of them (each computed as the whole pass computes it: the pass is
/// causal, and a boundary's emission reads the trajectory and the speed at that boundary, the
/// speed from its neighbours, which the prefix holds but for the last boundary), plus restAfter
/// of the samples after. Only for an emission of the engine's own (no edge filter, no counter, no
/// slip channel by pulse): rankPrefixUsable().
double rankLinePrefixBound(Engine::Impl& m, const std::vector<std::unique_ptr<effects::ModelTerm>>& terms,
                           const Observations& obs, const std::vector<double>& offsets, double u0, double nuPerSec,
                           std::vector<double>& u, std::vector<double>& speed, double slipFloor, std::size_t prefixB,
                           const std::vector<double>& restAfter, bool keepTables = false);

/// Whether rankLinePrefixBound() holds for m's model (its slots as the last line laid them).
bool rankPrefixUsable(const Engine::Impl& m);

/// The boundaries of the prefix that holds `want` samples before its last boundary (0: the block
/// is too short for that prefix to save anything: the prefix would be more than 2/3 of it).
std::size_t rankPrefixBoundaries(const Engine::Impl& m, std::size_t want);

/// Whether a line whose likelihood is at most `most` (rankLinePrefixBound()) is ruled out against
/// the kept threshold `bound` (the kKeep-th best score so far): `most` below `bound` by more than
/// the sums' rounding (a relative margin of 1e-9, as the forward pass's own early stop).
bool rankPrefixRulesOut(double most, double bound);

}  // namespace rwtacho::analysis
