#include "rwtacho/io/message_text.hpp"

#include <cstdio>

namespace rwtacho::io {

std::string forMessage(const std::string& s) {
  std::string out;
  const std::size_t n = s.size() < kMessageTextMax ? s.size() : kMessageTextMax;
  out.reserve(n + 24);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\\') {
      out += "\\\\";
    } else if (c >= 0x20 && c <= 0x7E) {
      out.push_back(static_cast<char>(c));
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (n < s.size()) {
    out += "...(" + std::to_string(s.size()) + " bytes)";
  }
  return out;
}

}  // namespace rwtacho::io
