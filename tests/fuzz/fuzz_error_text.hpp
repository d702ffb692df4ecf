// The shape every rejection of outside input must have, checked by the fuzz targets of the
// line-oriented readers: "NAME:LINE: problem" with a line the input has, or "NAME: problem" for
// the whole input; one printable line of bounded length whatever bytes the input held.
#pragma once

#include <cstdlib>
#include <string>

#include "fuzz_check.hpp"

namespace fuzz {

/// Lines of `text` as io::LineReader numbers them (LF, CRLF and a lone CR end a line; a last line
/// without one counts).
inline std::size_t lineCount(const std::string& text) {
  std::size_t n = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    n += text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n')) ? 1U : 0U;
  }
  return n;
}

/// `err` is one printable line of at most `maxBytes` (and says something): never raw input bytes.
inline void checkPrintable(const std::string& err, std::size_t maxBytes, const std::string& what) {
  FUZZ_CHECK(err.size() > 5 && err.size() <= maxBytes, what + " of " + std::to_string(err.size()) + " bytes");
  for (const char c : err) {
    FUZZ_CHECK(c >= 0x20 && c <= 0x7E, what + " holds an unprintable byte: " + err);
  }
}

/// `err` names `name` and, unless it is about the whole input, a line of `text`.
inline void checkNamedError(const std::string& text, const std::string& name, const std::string& err) {
  const std::string prefix = name + ":";
  FUZZ_CHECK(err.rfind(prefix, 0) == 0, "error does not name the input: " + err);
  for (const char c : err) {
    FUZZ_CHECK(c >= 0x20 && c <= 0x7E, "error holds an unprintable byte: " + err);
  }
  FUZZ_CHECK(err.size() <= 600, "error of " + std::to_string(err.size()) + " bytes");
  const std::string rest = err.substr(prefix.size());
  if (!rest.empty() && rest[0] == ' ') {
    FUZZ_CHECK(rest.size() > 4, "error says nothing: " + err);
    return;
  }
  char* end = nullptr;
  const unsigned long line = std::strtoul(rest.c_str(), &end, 10);
  FUZZ_CHECK(end != rest.c_str() && *end == ':' && end[1] == ' ', "error has no 'LINE: ': " + err);
  FUZZ_CHECK(line >= 1 && line <= lineCount(text), "error names a line the input does not have: " + err);
  FUZZ_CHECK(std::string(end + 2).size() > 3, "error says nothing: " + err);
}

}  // namespace fuzz
