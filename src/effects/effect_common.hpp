// Shared by the effect implementations (not a public header).
#pragma once

#include "rwtacho/effects/effect.hpp"
#include "rwtacho/effects/params.hpp"

namespace rwtacho::effects {
inline constexpr double kPi = 3.141592653589793;
inline constexpr double kDegPerRad = 180.0 / kPi;
}  // namespace rwtacho::effects
