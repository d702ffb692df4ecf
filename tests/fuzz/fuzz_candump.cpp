// libFuzzer target: the candump -L reader (can::parseCandumpLine, one line) and its decoding into
// the count-log contract (can::countLogFromCandump, a whole log, with either boundary placement).
// A line it accepts must round-trip: formatted again (when its interface name is one the writer
// takes) and parsed back, it gives the same record, and the timestamp's seconds are the digits
// written (no overflow). A log it decodes must be a well-formed count log (increasing times, one
// value per column per sample, P and Ts set) that the count-log writer and reader carry over
// unchanged; a log it rejects gets "NAME:LINE: ..." with a line the log has, or "NAME: ..." for
// the whole log.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"
#include "fuzz_count_log_roundtrip.hpp"
#include "fuzz_error_text.hpp"
#include "rwtacho/can/candump_count_log.hpp"
#include "rwtacho/can/candump_log.hpp"

namespace {

using rwtacho::can::CandumpRecord;

bool sameFrame(const rwtacho::hal::CanFrame& a, const rwtacho::hal::CanFrame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.extended != b.extended || a.rtr != b.rtr || a.error != b.error) {
    return false;
  }
  for (std::uint32_t i = 0; i < a.dlc && i < 8U && !a.rtr; ++i) {
    if (a.data[i] != b.data[i]) {
      return false;
    }
  }
  return true;
}

void checkLine(const std::string& line) {
  CandumpRecord r;
  const std::string err = rwtacho::can::parseCandumpLine(line, r);
  if (!err.empty()) {
    fuzz::checkPrintable(err, 199, "line error");
    return;
  }
  // the seconds the line wrote are the seconds read (digits between '(' and '.')
  const std::string secText = line.substr(1, line.find('.') - 1);
  std::size_t nz = 0;
  while (nz + 1 < secText.size() && secText[nz] == '0') {
    ++nz;
  }
  FUZZ_CHECK(std::to_string(r.timestampUs / 1000000U) == secText.substr(nz),
             "timestamp " + std::to_string(r.timestampUs) + " us from seconds '" + secText + "'");
  if (r.fd || r.interface.find('\0') != std::string::npos || !rwtacho::can::isValidInterfaceName(r.interface.c_str())) {
    return;
  }
  FUZZ_CHECK(r.frame.dlc <= 8U, "dlc above 8");
  const std::string again = rwtacho::can::formatCandumpLine(r.frame, r.timestampUs, r.interface.c_str());
  CandumpRecord back;
  const std::string err2 = rwtacho::can::parseCandumpLine(again, back);
  FUZZ_CHECK(err2.empty(), "the writer's line '" + again + "' does not parse: " + err2);
  FUZZ_CHECK(back.timestampUs == r.timestampUs && back.interface == r.interface && sameFrame(back.frame, r.frame),
             "'" + line + "' -> '" + again + "' is not the same frame");
  FUZZ_CHECK(rwtacho::can::formatCandumpLine(back.frame, back.timestampUs, back.interface.c_str()) == again,
             "the writer is not stable");
}

void checkLog(const std::string& text, rwtacho::can::BoundaryMode mode) {
  rwtacho::io::CountLog log;
  const std::string err = rwtacho::can::countLogFromCandump(text, "fuzz.log", log, mode);
  if (!err.empty()) {
    fuzz::checkNamedError(text, "fuzz.log", err);
    return;
  }
  FUZZ_CHECK(log.size() > 0 && log.count.size() == log.t.size(), "sample columns differ in length");
  FUZZ_CHECK(log.pulsesPerRev && *log.pulsesPerRev > 0 && log.tsSec && *log.tsSec > 0.0, "P or Ts missing");
  for (std::size_t i = 1; i < log.t.size(); ++i) {
    FUZZ_CHECK(log.t[i] > log.t[i - 1], "times not increasing at sample " + std::to_string(i));
  }
  FUZZ_CHECK(log.extra.size() == log.extraColumns.size(), "extra columns without names");
  for (const auto& col : log.extra) {
    FUZZ_CHECK(col.size() == log.t.size(), "an extra column of another length");
  }
  for (const auto c : log.count) {
    FUZZ_CHECK(c >= 0 && c <= 0xFFFFFFFFLL, "count outside the 32-bit signal");
  }
  // what the decoder produced is a count log the contract's writer and reader carry unchanged
  fuzz::checkCountLogRoundTrip(log, "the decoded log");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    end = end == std::string::npos ? text.size() : end;
    checkLine(text.substr(start, end - start));
    start = end + 1;
  }
  checkLog(text, rwtacho::can::BoundaryMode::Auto);
  checkLog(text, rwtacho::can::BoundaryMode::Received);
  return 0;
}
