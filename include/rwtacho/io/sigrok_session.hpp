// Reading one logic channel of a sigrok session file (.sr, what sigrok-cli and PulseView save):
// a ZIP archive (io/zip_archive.hpp) with
//   version     "1" or "2" (the srzip format version; others are refused)
//   metadata    INI: [device 1] capturefile=logic-1, samplerate=1 MHz, unitsize=1, total probes=8,
//               probe1=D0, probe3=D2, ... (probeN: channel N-1, only the enabled channels)
//   logic-1-1, logic-1-2, ...   the samples, `unitsize` bytes each, little-endian (version 2;
//               version 1 has one member named `capturefile`)
// The enabled channels are packed in the order of their probe numbers: the k-th listed probe is
// bit k of a sample (what libsigrok 0.5 writes and reads back). Analog channels are ignored.
#pragma once

#include <string>

#include "rwtacho/io/logic_trace.hpp"

namespace rwtacho::io {

/// Reads `path` and keeps the level changes of `channel` (a name such as "D0", or a 0-based
/// index into the capture's channel list). Returns "" or "PATH: problem" (not a ZIP archive,
/// truncated, a corrupt member, an unsupported version, no such channel: the list of channels).
std::string readSigrokSession(const std::string& path, const std::string& channel, LogicTrace& out);
/// The same from the file's bytes already in memory (`name` is used in messages).
std::string parseSigrokSession(std::string bytes, const std::string& name, const std::string& channel, LogicTrace& out);

/// "1 MHz", "250 kHz", "1000000", "2.5 GHz" -> Hz. False if not a sample rate.
bool parseSampleRate(const std::string& text, double& hz);

}  // namespace rwtacho::io
