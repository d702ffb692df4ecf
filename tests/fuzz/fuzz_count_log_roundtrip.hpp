// What a reader produced from outside input is a count log the contract's writer and reader
// carry unchanged (io/count_log.hpp): checked by the fuzz targets whose output is a count log.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"
#include "rwtacho/io/count_log.hpp"

namespace fuzz {

/// Writes `log` with the contract's writer and reads it back: it must write, read back, and keep
/// its counts and its length. `what` names the log in the messages.
inline void checkCountLogRoundTrip(const rwtacho::io::CountLog& log, const std::string& what) {
  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = ::open_memstream(&buf, &len);
  FUZZ_CHECK(f != nullptr, "open_memstream");
  const std::string werr = rwtacho::io::writeCountLog(f, log, "fuzz-out");
  std::fclose(f);
  const std::string csv(buf, len);
  std::free(buf);
  FUZZ_CHECK(werr.empty(), what + " cannot be written: " + werr);
  rwtacho::io::CountLog back;
  const std::string rerr = rwtacho::io::parseCountLog(csv, "fuzz-out", back);
  FUZZ_CHECK(rerr.empty(), what + ", written, does not read back: " + rerr);
  FUZZ_CHECK(back.count == log.count && back.size() == log.size(), "counts changed through the CSV");
}

}  // namespace fuzz
