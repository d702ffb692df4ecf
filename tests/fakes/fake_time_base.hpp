// Fake of hal::TimeBase (hal/include/rwtacho/hal/time_base.hpp): time moves only when the test
// says so.
#pragma once

#include <cstdint>

#include "rwtacho/hal/time_base.hpp"

namespace rwtacho::fakes {

class FakeTimeBase final : public hal::TimeBase {
 public:
  explicit FakeTimeBase(std::uint64_t startUs = 0U, std::uint32_t resolutionNs = 1000U)
      : nowUs_(startUs), resolutionNs_(resolutionNs) {}
  void advanceUs(std::uint64_t us) { nowUs_ += us; }
  std::uint64_t nowUs() const override { return nowUs_; }
  std::uint32_t resolutionNs() const override { return resolutionNs_; }

 private:
  std::uint64_t nowUs_;
  std::uint32_t resolutionNs_;
};

}  // namespace rwtacho::fakes
