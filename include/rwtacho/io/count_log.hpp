// The count log: the CSV contract between the simulator, real wheel logs and the analysis.
//
//   # pulses_per_rev: 18        header lines "# key: value"; pulses_per_rev and ts are the
//   # ts: 0.1                   known keys, others are kept as metadata; other '#' lines are comments
//   t,count,ref_rpm             column line: t and count required, ref_rpm optional, others may follow
//   0.100000,1,50.000000        t: nominal sample time (s); count: pulses in (t-Ts, t]; ref_rpm: true speed
//
// The reader rejects, with FILE:LINE and what is wrong, every malformed input: missing columns,
// non-numeric fields, negative or fractional counts, non-increasing time, a wrong header, an
// empty file. Nothing it reads is discarded on the way: metadata and extra columns are kept.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rwtacho::io {

struct CountLog {
  std::optional<int> pulsesPerRev;
  std::optional<double> tsSec;
  std::map<std::string, std::string> metadata;  ///< every "# key: value" line, incl. the known ones
  std::vector<double> t;
  std::vector<std::int64_t> count;
  std::vector<double> refRpm;                   ///< empty when the log has no ref_rpm column
  std::vector<std::string> extraColumns;        ///< names of columns after the known ones
  std::vector<std::vector<double>> extra;       ///< one vector per extra column (NaN if empty)
  bool hasRef() const { return !refRpm.empty(); }
  std::size_t size() const { return t.size(); }
};

/// Reads `path`. Returns "" or "PATH:LINE: problem".
std::string readCountLog(const std::string& path, CountLog& out);
/// Same, from text already in memory (`name` is used in messages). For tests and fuzzing.
std::string parseCountLog(const std::string& text, const std::string& name, CountLog& out);

/// Writes a count log in the contract format (t and ref_rpm with 6 decimals). Extra columns are
/// written with %.10g. Returns "" or an error.
std::string writeCountLog(const std::string& path, const CountLog& log);

}  // namespace rwtacho::io
