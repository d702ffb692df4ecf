// The forward pass and Viterbi when a slip channel depends on which pulses pass or on the
// sample's history (PulseSlips active): forward_pass.cpp's steps, computed only on the states
// that carry weight (see pulse_forward.cpp).
#pragma once

#include "engine_impl.hpp"

namespace rwtacho::analysis {

struct Emission;
void runForwardByPulse(Engine::Impl& m, const Emission& em, double slipFloor, ForwardOut& out);
void runViterbiByPulse(Engine::Impl& m, const Emission& em, double slipFloor);

}  // namespace rwtacho::analysis
