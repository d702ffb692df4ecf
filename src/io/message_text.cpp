#include "rwtacho/io/message_text.hpp"

#include <cstdio>
#include <string>

namespace rwtacho::io {

std::string forMessage(const std::string& s) {
  std::string out;
  out.reserve(kMessageTextMax + 24);
  std::size_t shown = 0;  // input bytes shown
  for (; shown < s.size(); ++shown) {
    const auto c = static_cast<unsigned char>(s[shown]);
    char piece[8];
    if (c == '\\') {
      std::snprintf(piece, sizeof piece, "\\\\");
    } else if (c >= 0x20 && c <= 0x7E) {
      std::snprintf(piece, sizeof piece, "%c", c);
    } else {
      std::snprintf(piece, sizeof piece, "\\x%02X", c);
    }
    const std::size_t len = std::char_traits<char>::length(piece);
    if (out.size() + len > kMessageTextMax) {
      break;
    }
    out.append(piece, len);
  }
  if (shown < s.size()) {
    out += "...(" + std::to_string(s.size()) + " bytes)";
  }
  return out;
}

}  // namespace rwtacho::io
