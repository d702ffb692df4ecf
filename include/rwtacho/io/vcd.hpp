// Reading one logic channel of a Value Change Dump (IEEE 1364 VCD, what simulators, sigrok-cli
// and many logic analyzers export):
//   $timescale 1 ns $end               (1, 10 or 100 of s, ms, us, ns, ps, fs; required)
//   $scope module top $end
//   $var wire 1 ! tacho $end           (type, width, identifier code, name[, bit range])
//   $upscope $end  $enddefinitions $end
//   #0 $dumpvars 0! $end  #1250 1!  #2500 0!  b1010 "  ...
// A channel is a 1-bit variable, by name ("tacho", or its scoped name "top.tacho") or by 0-based
// index in declaration order; one bit of a vector is chosen as "bus[3]". x and z are unknown
// levels: an edge is a change between known 0 and 1 (0 -> x -> 1 is one rising edge, at the 1).
#pragma once

#include <string>

#include "rwtacho/io/logic_trace.hpp"

namespace rwtacho::io {

/// Reads `path`. Returns "" or "PATH:LINE: problem" (no $timescale, an unknown identifier,
/// time going back, a declaration cut off by the end of the file, no such channel: the list).
std::string readVcd(const std::string& path, const std::string& channel, LogicTrace& out);
/// The same from text already in memory (`name` is used in messages).
std::string parseVcd(const std::string& text, const std::string& name, const std::string& channel, LogicTrace& out);

}  // namespace rwtacho::io
