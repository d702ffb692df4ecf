// Input text quoted in an error message: what a reader shows of a bad field or line. Outside
// input may be binary or huge (a 1 MB line, a NUL byte, terminal escape codes); the message must
// stay one readable line, so control and non-ASCII bytes are escaped (\xNN) and long text is cut.
#pragma once

#include <cstddef>
#include <string>

namespace rwtacho::io {

/// Longest input text a message quotes, in characters of the message (an escaped byte takes 4).
inline constexpr std::size_t kMessageTextMax = 60;

/// `s` printable: bytes outside 0x20..0x7E as \xNN (and '\' as \\), cut where the quoted text
/// would pass kMessageTextMax characters, with "...(N bytes)" (the input's size) appended.
std::string forMessage(const std::string& s);

}  // namespace rwtacho::io
