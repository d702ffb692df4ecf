// The count log: the CSV contract between the simulator, real wheel logs and the analysis.
//
//   # pulses_per_rev: 18        header lines "# key: value"; pulses_per_rev and ts are the
//   # ts: 0.1                   known keys, others are kept as metadata; other '#' lines are comments
//   t,count,ref_rpm             column line: t and count required, ref_rpm optional, others may follow
//   0.100000,1,50.000000        t: nominal sample time (s); count: pulses in (t-Ts, t]; ref_rpm: true speed
//
// The reader rejects, with FILE:LINE and what is wrong, every malformed input: missing columns,
// non-numeric fields, negative or fractional counts, non-increasing time, a wrong header (a bad
// or repeated pulses_per_rev/ts, a known key without ':' or after the column line, a duplicate
// column), ragged rows, an empty file. It accepts LF, CRLF and CR line ends and a UTF-8 byte
// order mark. Nothing it reads is discarded on the way: metadata and extra columns are kept
// (extra fields as numbers and as their exact text).
#pragma once

#include <cstdint>
#include <cstdio>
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
  std::vector<double> refRpm;              ///< empty when the log has no ref_rpm column
  std::vector<std::string> extraColumns;   ///< names of columns after the known ones
  std::vector<std::vector<double>> extra;  ///< one vector per extra column (NaN if not a number)
  /// The exact text of each extra field, as read (empty when the log was built in memory; the
  /// writer then formats `extra` with %.10g).
  std::vector<std::vector<std::string>> extraText;
  bool hasRef() const { return !refRpm.empty(); }
  std::size_t size() const { return t.size(); }
};

/// Reads `path`. Returns "" or "PATH:LINE: problem".
std::string readCountLog(const std::string& path, CountLog& out);
/// Same, from text already in memory (`name` is used in messages). For tests and fuzzing.
std::string parseCountLog(const std::string& text, const std::string& name, CountLog& out);

/// Writes a count log in the contract format: t with 6 decimals (more when Ts < 1 ms, so that
/// the times stay increasing and within 1e-4 Ts), ref_rpm with 6 decimals, extra columns as
/// their text or with %.10g. The file is replaced only when complete (io/atomic_file.hpp): a
/// failed write leaves an existing file untouched. Returns "" or an error.
std::string writeCountLog(const std::string& path, const CountLog& log);
/// The same into an open stream (`name` for messages); the caller closes it.
std::string writeCountLog(std::FILE* f, const CountLog& log, const std::string& name);
/// Decimals used for the t column of a log with sampling period tsSec.
int timeDecimals(double tsSec);

}  // namespace rwtacho::io
