// The demo wheel's recording: the tacho edge times the board's edge input replays, in SYSCLK
// cycles from the replay's start. Generated at build time by wheel_edges.py from the wheel's
// speed, pulse count and misplacement (firmware/tacho_demo/CMakeLists.txt holds the values).
#pragma once

#include <cstdint>

namespace rwtacho::demo {

extern const std::uint32_t kWheelEdgeCount;
extern const std::uint32_t kWheelEdgeCycles[];

}  // namespace rwtacho::demo
