// Viterbi's backtrack over one segment of boundaries: the most likely A_b from the segment's last
// state back through the stored best predecessors (shared by both forward passes), from dense rows
// of back pointers (forward_pass.cpp) or from rows kept only where a step reached (SparseBack,
// pulse_forward.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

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

/// Back pointers kept per boundary only over the states first..last its step reached; every other
/// state of the window points to the boundary's `fallback` (the best previous state): the same
/// pointers as a dense row filled with the fallback first, in memory that follows the states with
/// weight, not the window.
struct SparseBack {
  /// a state no previous state's slips reached in the step's scratch row (a window has fewer
  /// states than this)
  static constexpr std::uint16_t kUnset = 0xFFFF;
  struct RowAt {
    std::size_t at = 0;  ///< the first entry in the store
    int first = 0;
    int last = -1;
    std::uint16_t fallback = 0;
  };
  std::vector<RowAt> rows;  ///< per boundary

  /// Appends scratch[first..last] to the store (kUnset there becomes the fallback) and sets the
  /// scratch row back to kUnset there.
  void keep(std::size_t b, int first, int last, std::uint16_t fallback, std::uint16_t* scratch,
            std::vector<std::uint16_t>& store) {
    RowAt& r = rows[b];
    r.at = store.size();
    r.first = first;
    r.last = last;
    r.fallback = fallback;
    for (int i = first; i <= last; ++i) {
      const std::uint16_t v = scratch[i];
      store.push_back(v == kUnset ? fallback : v);
      scratch[i] = kUnset;
    }
  }
  int at(const std::vector<std::uint16_t>& store, std::size_t b, int s) const {
    const RowAt& r = rows[b];
    return (s >= r.first && s <= r.last) ? store[r.at + static_cast<std::size_t>(s - r.first)] : r.fallback;
  }
};

/// backtrackSegment() over SparseBack's rows (their store: m.back).
inline void backtrackSparse(Engine::Impl& m, const SparseBack& sb, std::size_t segStart, std::size_t endB, int s) {
  for (std::size_t b = endB + 1; b-- > segStart;) {
    m.path[b] = m.winLo[b] + s;
    if (b > segStart) {
      s = sb.at(m.back, b, s);
    }
  }
}

}  // namespace rwtacho::analysis
