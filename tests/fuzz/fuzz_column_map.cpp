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
    FUZZ_CHECK(merr.size() > 5 && merr.size() <= 600, "mapping error of " + std::to_string(merr.size()) + " bytes");
    for (const char c : merr) {
      FUZZ_CHECK(c >= 0x20 && c <= 0x7E, "mapping error holds an unprintable byte: " + merr);
    }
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
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = ::open_memstream(&buf, &len);
  FUZZ_CHECK(f != nullptr, "open_memstream");
  const std::string werr = rwtacho::io::writeCountLog(f, log, "fuzz-out");
  std::fclose(f);
  const std::string csv(buf, len);
  std::free(buf);
  FUZZ_CHECK(werr.empty(), "the mapped log cannot be written: " + werr);
  rwtacho::io::CountLog back;
  const std::string rerr = rwtacho::io::parseCountLog(csv, "fuzz-out", back);
  FUZZ_CHECK(rerr.empty(), "the mapped log, written, does not read back: " + rerr);
  FUZZ_CHECK(back.count == log.count && back.size() == log.size(), "counts changed through the CSV");
  return 0;
}
