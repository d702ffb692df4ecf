// Rolling sequence number accounting (can/sequence.hpp).
#include "rwtacho/can/sequence.hpp"

namespace rwtacho::can {

SeqVerdict SequenceTracker::accept(std::uint8_t seq) {
  ++received_;
  if (!primed_) {
    primed_ = true;
    last_ = seq;
    return SeqVerdict::First;
  }
  const std::uint8_t step = static_cast<std::uint8_t>(seq - last_);  // wrapping difference
  if (step == 0U) {
    ++duplicates_;
    return SeqVerdict::Duplicate;
  }
  if (step > 128U) {
    ++reordered_;  // an old frame: last_ stays the newest seen
    return SeqVerdict::Reordered;
  }
  last_ = seq;
  if (step == 1U) {
    return SeqVerdict::InOrder;
  }
  lost_ += static_cast<std::uint32_t>(step) - 1U;
  return SeqVerdict::Gap;
}

}  // namespace rwtacho::can
