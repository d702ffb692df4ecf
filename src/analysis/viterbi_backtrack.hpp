// Viterbi's backtrack over one segment of boundaries: the most likely A_b from the segment's last
// state back through the stored best predecessors (shared by both forward passes).
#pragma once

#include <cstddef>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

/// Writes m.path[segStart..endB], starting from state s (an index into the window) at endB.
inline void backtrackSegment(Engine::Impl& m, int win, std::size_t segStart, std::size_t endB, int s) {
  for (std::size_t b = endB + 1; b-- > segStart;) {
    m.path[b] = m.winLo[b] + s;
    if (b > segStart) {
      s = m.back[b * static_cast<std::size_t>(win) + static_cast<std::size_t>(s)];
    }
  }
}

}  // namespace rwtacho::analysis
