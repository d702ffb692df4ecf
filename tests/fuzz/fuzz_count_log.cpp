// libFuzzer target: the count-log CSV reader (io::parseCountLog), the contract every outside log
// goes through. A log it accepts must round-trip through the writer: read, write, read back gives
// the same header, metadata, columns, counts and extra text, and the times and reference speeds
// within the writer's stated precision; writing the read-back log again gives the same bytes. A
// log it rejects must get an error "NAME:LINE: ..." with a line that exists, or "NAME: ..." for
// a problem of the whole file.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"
#include "rwtacho/io/count_log.hpp"

namespace {

std::string writeToString(const rwtacho::io::CountLog& log, std::string& err) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = ::open_memstream(&buf, &len);
  FUZZ_CHECK(f != nullptr, "open_memstream");
  err = rwtacho::io::writeCountLog(f, log, "fuzz-out");
  std::fclose(f);
  std::string s(buf, len);
  std::free(buf);
  return s;
}

std::size_t lineCount(const std::string& text) {
  std::size_t n = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    n += (text[i] == '\n' || (text[i] == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) ? 1U : 0U;
  }
  return n;
}

void checkRejection(const std::string& text, const std::string& err) {
  FUZZ_CHECK(err.rfind("fuzz:", 0) == 0, "error does not name the input: " + err);
  // one readable line of bounded length, whatever the input held
  for (const char c : err) {
    FUZZ_CHECK(c >= 0x20 && c <= 0x7E, "error holds an unprintable byte");
  }
  FUZZ_CHECK(err.size() <= 400, "error of " + std::to_string(err.size()) + " bytes");
  const std::string rest = err.substr(5);
  if (!rest.empty() && rest[0] == ' ') {
    return;  // a whole-file problem ("empty log", "no data rows")
  }
  char* end = nullptr;
  const unsigned long line = std::strtoul(rest.c_str(), &end, 10);
  FUZZ_CHECK(end != rest.c_str() && *end == ':' && end[1] == ' ', "error has no 'LINE: ': " + err);
  FUZZ_CHECK(line >= 1 && line <= lineCount(text), "error names a line the input does not have: " + err);
  FUZZ_CHECK(std::string(end + 2).size() > 3, "error says nothing: " + err);
}

void checkSame(const rwtacho::io::CountLog& a, const rwtacho::io::CountLog& b) {
  FUZZ_CHECK(a.size() == b.size(), "row count changed");
  FUZZ_CHECK(a.pulsesPerRev == b.pulsesPerRev, "pulses_per_rev changed");
  FUZZ_CHECK(a.tsSec.has_value() == b.tsSec.has_value(), "ts appeared or vanished");
  FUZZ_CHECK(a.count == b.count, "counts changed");
  FUZZ_CHECK(a.extraColumns == b.extraColumns, "extra columns changed");
  FUZZ_CHECK(a.extraText == b.extraText, "extra text changed");
  FUZZ_CHECK(a.hasRef() == b.hasRef(), "ref_rpm appeared or vanished");
  for (const auto& [k, v] : a.metadata) {
    if (k != "pulses_per_rev" && k != "ts") {
      const auto it = b.metadata.find(k);
      FUZZ_CHECK(it != b.metadata.end() && it->second == v, "metadata '" + k + "' changed");
    }
  }
  if (a.tsSec) {
    FUZZ_CHECK(std::fabs(*a.tsSec - *b.tsSec) <= 1e-9 * *a.tsSec, "ts changed beyond %.10g");
  }
  const double ts = a.tsSec.value_or(a.size() >= 2 ? a.t[1] - a.t[0] : 0.0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double tol = std::max({1e-4 * std::fabs(ts), 5e-7, 1e-15 * std::fabs(a.t[i])});
    FUZZ_CHECK(std::fabs(a.t[i] - b.t[i]) <= tol, "t of row " + std::to_string(i) + " moved beyond 1e-4 Ts");
    if (a.hasRef()) {
      const double rtol = std::max(5.0000001e-7, 1e-15 * std::fabs(a.refRpm[i]));
      FUZZ_CHECK(std::fabs(a.refRpm[i] - b.refRpm[i]) <= rtol, "ref_rpm of row " + std::to_string(i) + " changed");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  rwtacho::io::CountLog log;
  const std::string err = rwtacho::io::parseCountLog(text, "fuzz", log);
  if (!err.empty()) {
    checkRejection(text, err);
    return 0;
  }
  std::string werr;
  const std::string written = writeToString(log, werr);
  FUZZ_CHECK(werr.empty(), "writer failed on a log the reader accepted: " + werr);
  rwtacho::io::CountLog back;
  const std::string berr = rwtacho::io::parseCountLog(written, "fuzz", back);
  FUZZ_CHECK(berr.empty(), "the writer's output does not read back: " + berr + "\n--- written:\n" + written);
  checkSame(log, back);
  const std::string again = writeToString(back, werr);
  FUZZ_CHECK(again == written, "writing the read-back log gives different bytes");
  return 0;
}
