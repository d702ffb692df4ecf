// libFuzzer target: the sigrok session reader (io::parseSigrokSession: ZIP directory, stored and
// deflated members, the INI metadata, the packed samples). Byte 0 chooses the channel asked for
// ("", "0", "1", "D0", "D2", "nosuch"), the rest is the file. A channel it reads must be a
// well-formed logic trace (fuzz_capture_check.hpp) with one tick per sample; a file it refuses
// gets one readable line naming it ("NAME: problem"). Memory stays bounded by what the file
// holds (-rss_limit_mb in CI): a member may not claim more than its data can give.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_capture_check.hpp"
#include "fuzz_check.hpp"
#include "rwtacho/io/sigrok_session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  static const char* const kChannels[] = {"", "0", "1", "D0", "D2", "nosuch"};
  const std::string channel = kChannels[data[0] % (sizeof kChannels / sizeof kChannels[0])];
  std::string bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  rwtacho::io::LogicTrace trace;
  const std::string err = rwtacho::io::parseSigrokSession(std::move(bytes), "fuzz.sr", channel, trace);
  if (!err.empty()) {
    FUZZ_CHECK(err.rfind("fuzz.sr: ", 0) == 0, "error does not name the file: " + err);
    FUZZ_CHECK(err.size() > 12 && err.size() <= 600, "error of " + std::to_string(err.size()) + " bytes: " + err);
    for (const char c : err) {
      FUZZ_CHECK(c >= 0x20 && c <= 0x7E, "error holds an unprintable byte: " + err);
    }
    return 0;
  }
  FUZZ_CHECK(trace.format == "sigrok session", "format '" + trace.format + "'");
  FUZZ_CHECK(trace.startTick == 0, "a sigrok capture starts at sample 0");
  fuzz::checkTrace(trace);
  return 0;
}
