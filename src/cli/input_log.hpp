// What `rwtacho analyze` reads as its LOG: a count log in the CSV contract, a telemetry export
// through a column mapping (--columns), or a logic-analyzer capture (.sr, .vcd) whose edges on
// one channel are counted per Ts (--channel, --edges, --boundary-phase). The format comes from
// --format, else from the file's content and extension. Every path ends in an io::CountLog.
#pragma once

#include <optional>
#include <string>

#include "args.hpp"
#include "rwtacho/io/count_log.hpp"

namespace rwtacho::cli {

struct InputOptions {
  std::optional<std::string> format;    ///< csv, sr, vcd
  std::optional<std::string> channel;   ///< capture channel: name or 0-based index
  std::optional<std::string> edges;     ///< rising (default), falling, both
  std::optional<double> boundaryPhase;  ///< seconds from the capture's start to the first boundary
  std::optional<std::string> columns;   ///< column mapping of a telemetry export
  std::optional<std::string> writeLog;  ///< write the count log made from the input here
};

/// Registers --format, --channel, --edges, --boundary-phase, --columns and --write-log.
void addInputOptions(ArgParser& ap, InputOptions& o);

/// Reads `path` as chosen by `o`; `tsSec` and `pulses` are the --ts and --pulses-per-rev flags (a
/// capture needs Ts to be counted; both go into the header of --write-log when the input has none).
/// Returns "" or an error naming the file and the problem; `note` gets what the user should know.
std::string loadInputLog(const std::string& path, const InputOptions& o, std::optional<double> tsSec,
                         std::optional<std::int64_t> pulses, io::CountLog& log, std::string& note);

}  // namespace rwtacho::cli
