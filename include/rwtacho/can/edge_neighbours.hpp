// The wheel-clock times of recently counted edges, by their number (the wheel's cumulative
// count), as the flight node learns them from WHEEL_COUNTER (a frame whose total moved gives the
// time of the edge numbered by that total) and WHEEL_EDGES frames; and TEL_EDGES' report of a
// tick's instant on the wheel's clock: the count there against the total the tick latched, and
// the nearest edges on either side. No heap, no floating point.
#pragma once

#include <array>
#include <cstdint>

#include "rwtacho/hal/can_port.hpp"

namespace rwtacho::can {

/// TEL_EDGES' fields. Distances are 1 + us (0: not known; 1023: at least 1022 us).
struct TickInstant {
  std::uint32_t instantUs = 0U;  ///< wheel clock, mod 2^24
  std::int32_t step = -128;      ///< edges at the instant minus the latched total (-128: not known)
  std::uint32_t beforeUs = 0U;   ///< the last edge before the instant
  std::uint32_t afterUs = 0U;    ///< the first edge after it
};

class KnownEdges {
 public:
  static constexpr std::uint32_t kSlots = 256U;   ///< edges remembered (by number modulo 256)
  static constexpr std::uint32_t kMaxStep = 64U;  ///< edges walked from the total to the instant
  /// Edge `number` of the wheel's cumulative count happened at `timeUs` (wheel clock, mod 2^24).
  void record(std::uint32_t number, std::uint32_t timeUs);
  /// The edges of a WHEEL_EDGES frame (already checked), numbered against the wheel total the
  /// last counter frame carried (their 16-bit numbers taken as a signed step from it).
  void recordEvents(const hal::CanFrame& f, std::uint32_t wheelTotal);
  /// The count at wheel-clock instant `instantUs` against total `n`, whose last edge was at
  /// `edgeUs`: known when every edge between them and the first one beyond are known. An edge
  /// stamped t (whole us, cut down) is before the instant when t < instant, after when t >
  /// instant; t == instant is not decided (not known).
  TickInstant countAt(std::uint32_t instantUs, std::uint32_t n, std::uint32_t edgeUs) const;
  /// Forgets every edge (the wheel restarted: its numbers start again).
  void clear();

 private:
  bool find(std::uint32_t number, std::uint32_t& timeUs) const;
  struct Slot {
    std::uint32_t number;
    std::uint32_t timeUs;
    bool valid;
  };
  std::array<Slot, kSlots> slots_{};
};

}  // namespace rwtacho::can
