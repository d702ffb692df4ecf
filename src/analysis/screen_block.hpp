// The screen block of a long log (diagnose.cpp): where the candidates are first tried, and how a
// candidate's figure on the block is put on the whole log's scale.
#pragma once

#include <cstddef>

#include "rwtacho/analysis/engine.hpp"

namespace rwtacho::analysis {

/// Where a block of `size` samples within [from, from + span) is screened: its centre, unless the
/// model does not fail there (the failure test of the whole log, on the block) while it fails
/// elsewhere: a rare failure (12 missed pulses in 20 000 samples at 10 rpm) can leave the centre
/// clean, and candidates screened on a clean block all gain nothing. Then the block that holds the
/// most error above the model's own (nll less its entropy, when ev has it) is screened instead.
std::size_t screenBlockStart(const Evaluation& ev, std::size_t from, std::size_t span, std::size_t size);

/// A screened candidate's delta BIC on the whole log's scale: its gain in log-likelihood per
/// sample on the block of `screenSamples` samples (its delta BIC there plus its penalty there),
/// times the whole log's length n, less the whole log's BIC penalty.
double scaleScreenedDeltaBic(double deltaBicScreen, int extraDof, std::size_t screenSamples, std::size_t n);

}  // namespace rwtacho::analysis
