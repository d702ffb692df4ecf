// Loss, duplicate and reorder accounting of a rolling 8-bit sequence number (every periodic
// frame of the protocol carries one in byte 0), libcsp/Cyphal style. No heap.
#pragma once

#include <cstdint>

namespace rwtacho::can {

enum class SeqVerdict : std::uint8_t { First, InOrder, Gap, Duplicate, Reordered };

class SequenceTracker {
 public:
  /// Accounts `seq`. A step of +1 is in order, 0 a duplicate, +2..+128 a gap of step-1 lost
  /// frames, anything else (-127..-1) a late frame (reordered). The window is the 8-bit range:
  /// a loss of 128 or more frames in a row reads as reordering (at 1 kHz, 128 ms of silence,
  /// which the receiver's silence timeout reports on its own).
  SeqVerdict accept(std::uint8_t seq);
  void reset() { primed_ = false; }
  std::uint32_t received() const { return received_; }
  std::uint32_t lost() const { return lost_; }
  std::uint32_t duplicates() const { return duplicates_; }
  std::uint32_t reordered() const { return reordered_; }
  std::uint8_t last() const { return last_; }

 private:
  bool primed_ = false;
  std::uint8_t last_ = 0U;
  std::uint32_t received_ = 0U;
  std::uint32_t lost_ = 0U;
  std::uint32_t duplicates_ = 0U;
  std::uint32_t reordered_ = 0U;
};

}  // namespace rwtacho::can
