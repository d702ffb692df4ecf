// What every logic channel a capture reader accepts must be (io/logic_trace.hpp), checked by the
// fuzz targets of the sigrok and VCD readers: edges at increasing ticks inside the capture,
// rising and falling alternating from the initial level, the chosen channel one of the capture's
// (or a bit of one of its vectors).
#pragma once

#include <algorithm>
#include <string>

#include "fuzz_check.hpp"
#include "rwtacho/io/logic_trace.hpp"

namespace fuzz {

inline void checkTrace(const rwtacho::io::LogicTrace& t) {
  // the chosen channel is one of the capture's, or one bit "NAME[k]" of one of its vectors
  FUZZ_CHECK(!t.channel.empty(), "a channel without a name");
  const std::string base = t.channel.back() == ']' ? t.channel.substr(0, t.channel.rfind('[')) : t.channel;
  FUZZ_CHECK(std::find(t.channels.begin(), t.channels.end(), t.channel) != t.channels.end() ||
                 std::any_of(t.channels.begin(), t.channels.end(),
                             [&](const std::string& c) { return t.channel != base && c.rfind(base, 0) == 0; }),
             "the chosen channel '" + t.channel + "' is not one of the capture's");
  FUZZ_CHECK(t.tickSec > 0.0, "tick of " + std::to_string(t.tickSec) + " s");
  FUZZ_CHECK(t.startTick <= t.endTick, "the capture ends before it starts");
  FUZZ_CHECK(t.initialLevel >= -1 && t.initialLevel <= 1, "initial level " + std::to_string(t.initialLevel));
  // merge the two edge lists: strictly increasing ticks, alternating kinds
  std::size_t r = 0, f = 0;
  std::int64_t last = t.startTick;
  int level = t.initialLevel;
  bool first = true;
  while (r < t.rising.size() || f < t.falling.size()) {
    const bool rise = f >= t.falling.size() || (r < t.rising.size() && t.rising[r] < t.falling[f]);
    const std::int64_t at = rise ? t.rising[r++] : t.falling[f++];
    FUZZ_CHECK(at >= t.startTick && at <= t.endTick, "an edge at tick " + std::to_string(at) + " outside the capture");
    FUZZ_CHECK(first ? at >= last : at > last, "edges not at increasing ticks (" + std::to_string(at) + ")");
    FUZZ_CHECK(level != (rise ? 1 : 0), std::string(rise ? "a rising" : "a falling") + " edge at level " +
                                            std::to_string(level) + ", tick " + std::to_string(at));
    level = rise ? 1 : 0;
    last = at;
    first = false;
  }
}

}  // namespace fuzz
