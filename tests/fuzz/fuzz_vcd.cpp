// libFuzzer target: the VCD capture reader (io::parseVcd). Byte 0 chooses the channel asked for
// ("", "0", "1", "tacho", "bench.tacho", "bus[2]", "nosuch"), the rest is the file. A channel it
// reads must be a well-formed logic trace (fuzz_capture_check.hpp); a file it refuses gets
// "NAME:LINE: ..." with a line the file has, or "NAME: ..." (fuzz_error_text.hpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_capture_check.hpp"
#include "fuzz_error_text.hpp"
#include "rwtacho/io/vcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) {
    return 0;
  }
  static const char* const kChannels[] = {"", "0", "1", "tacho", "bench.tacho", "bus[2]", "nosuch"};
  const std::string channel = kChannels[data[0] % (sizeof kChannels / sizeof kChannels[0])];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  rwtacho::io::LogicTrace trace;
  const std::string err = rwtacho::io::parseVcd(text, "fuzz.vcd", channel, trace);
  if (!err.empty()) {
    fuzz::checkNamedError(text, "fuzz.vcd", err);
    return 0;
  }
  FUZZ_CHECK(trace.format == "VCD", "format '" + trace.format + "'");
  fuzz::checkTrace(trace);
  return 0;
}
