// libFuzzer target: a telemetry export read through a column mapping (`rwtacho analyze --columns`:
// io::parseColumnMapping, io::parseMappedLog). The first line is the mapping, the rest the export.
// A mapping it refuses gets one printable line naming the problem; an export it refuses gets
// "NAME:LINE: ..." with a line the export has, or "NAME: ..." for the whole export. An export it
// reads must be a count log that the contract's CSV writer and reader carry unchanged (the
// analysis then reads the same samples as from a contract log).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"
#include "fuzz_count_log_roundtrip.hpp"
#include "fuzz_error_text.hpp"
#include "rwtacho/io/column_map.hpp"
#include "rwtacho/io/count_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = input.find('\n');
  if (nl == std::string::npos) {
    return 0;
  }
  const std::string spec = input.substr(0, nl);
  const std::string text = input.substr(nl + 1);
  rwtacho::io::ColumnMapping map;
  const std::string merr = rwtacho::io::parseColumnMapping(spec, map);
  if (!merr.empty()) {
    fuzz::checkPrintable(merr, 600, "mapping error");
    return 0;
  }
  rwtacho::io::CountLog log;
  const std::string err = rwtacho::io::parseMappedLog(text, "fuzz.csv", map, log);
  if (!err.empty()) {
    fuzz::checkNamedError(text, "fuzz.csv", err);
    return 0;
  }
  FUZZ_CHECK(log.count.size() == log.t.size(), "sample columns differ in length");
  FUZZ_CHECK(log.refRpm.empty() || log.refRpm.size() == log.t.size(), "ref_rpm of another length");
  for (std::size_t i = 1; i < log.t.size(); ++i) {
    FUZZ_CHECK(log.t[i] > log.t[i - 1], "times not increasing at sample " + std::to_string(i));
  }
  for (const auto c : log.count) {
    FUZZ_CHECK(c >= 0, "a negative count");
  }
  fuzz::checkCountLogRoundTrip(log, "the mapped log");
  return 0;
}
