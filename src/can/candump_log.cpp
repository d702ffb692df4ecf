// candump -L lines: writer and parser (can/candump_log.hpp).
#include "rwtacho/can/candump_log.hpp"

#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstring>

namespace rwtacho::can {

bool isValidInterfaceName(const char* iface) {
  if (iface == nullptr || *iface == '\0' || std::strlen(iface) > 15U) {
    return false;
  }
  for (const char* p = iface; *p != '\0'; ++p) {
    if (std::isalnum(static_cast<unsigned char>(*p)) == 0) {
      return false;
    }
  }
  return true;
}

std::string formatCandumpLine(const hal::CanFrame& f, std::uint64_t timestampUs, const char* iface) {
  char buf[96];
  int n = std::snprintf(buf, sizeof buf, "(%" PRIu64 ".%06" PRIu64 ") %s ", timestampUs / 1000000U,
                        timestampUs % 1000000U, iface);
  std::string s(buf, static_cast<std::size_t>(n));
  if (f.error) {
    n = std::snprintf(buf, sizeof buf, "%08" PRIX32 "#", (f.id & 0x1FFFFFFFU) | kCandumpErrFlag);
  } else if (f.extended) {
    n = std::snprintf(buf, sizeof buf, "%08" PRIX32 "#", f.id & 0x1FFFFFFFU);
  } else {
    n = std::snprintf(buf, sizeof buf, "%03" PRIX32 "#", f.id & 0x7FFU);
  }
  s.append(buf, static_cast<std::size_t>(n));
  if (f.rtr) {
    s += 'R';
    if (f.dlc > 0U) {
      s += static_cast<char>('0' + (f.dlc > 8U ? 8U : f.dlc));
    }
    return s;
  }
  for (std::uint32_t i = 0U; i < f.dlc && i < 8U; ++i) {
    std::snprintf(buf, sizeof buf, "%02X", f.data[i]);
    s += buf;
  }
  return s;
}

namespace {
int hexDigit(char c) {
  if (c >= '0' && c <= '9')
    return c - '0';
  if (c >= 'a' && c <= 'f')
    return c - 'a' + 10;
  if (c >= 'A' && c <= 'F')
    return c - 'A' + 10;
  return -1;
}
}  // namespace

std::string parseCandumpLine(const std::string& line, CandumpRecord& out) {
  out = CandumpRecord{};
  std::size_t i = 0;
  if (line.empty() || line[0] != '(') {
    return "expected the timestamp '(seconds.micros)' at the start of the line";
  }
  ++i;
  std::uint64_t sec = 0;
  std::size_t digits = 0;
  while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i])) != 0 && digits < 19U) {
    sec = sec * 10U + static_cast<std::uint64_t>(line[i] - '0');
    ++i;
    ++digits;
  }
  if (digits == 0U || i >= line.size() || line[i] != '.') {
    return "malformed timestamp (expected (seconds.micros))";
  }
  ++i;
  std::uint64_t frac = 0;
  digits = 0;
  while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i])) != 0) {
    if (digits < 6U) {
      frac = frac * 10U + static_cast<std::uint64_t>(line[i] - '0');
    }
    ++i;
    ++digits;
  }
  if (digits == 0U || i >= line.size() || line[i] != ')') {
    return "malformed timestamp (expected (seconds.micros))";
  }
  for (std::size_t d = digits; d < 6U; ++d) {
    frac *= 10U;
  }
  // microseconds since 1970 in 64 bits: seconds beyond would wrap around into a wrong time
  constexpr std::uint64_t kMaxUs = ~std::uint64_t{0};
  if (sec > kMaxUs / 1000000U || sec * 1000000U > kMaxUs - frac) {
    return "timestamp beyond 64-bit microseconds (at most 18446744073709.551615 s)";
  }
  out.timestampUs = sec * 1000000U + frac;
  ++i;
  if (i >= line.size() || line[i] != ' ') {
    return "expected a space after the timestamp";
  }
  ++i;
  const std::size_t ifStart = i;
  while (i < line.size() && line[i] != ' ') {
    ++i;
  }
  out.interface = line.substr(ifStart, i - ifStart);
  if (out.interface.empty() || i >= line.size()) {
    return "missing interface name or frame";
  }
  ++i;
  const std::size_t hash = line.find('#', i);
  if (hash == std::string::npos) {
    return "missing '#' between id and data";
  }
  const std::size_t idLen = hash - i;
  if (idLen != 3U && idLen != 8U) {
    return "the id must have 3 hex digits (standard) or 8 (extended)";
  }
  std::uint32_t id = 0;
  for (std::size_t k = i; k < hash; ++k) {
    const int h = hexDigit(line[k]);
    if (h < 0) {
      return "the id is not hexadecimal";
    }
    id = (id << 4U) | static_cast<std::uint32_t>(h);
  }
  hal::CanFrame& f = out.frame;
  f.extended = idLen == 8U;
  if (f.extended) {
    f.error = (id & kCandumpErrFlag) != 0U;
    f.id = id & 0x1FFFFFFFU;
  } else {
    if (id > 0x7FFU) {
      return "a standard id above 7FF";
    }
    f.id = id;
  }
  i = hash + 1;
  if (i < line.size() && line[i] == '#') {
    out.fd = true;  // CAN FD: id##<flags><data>
    return "";
  }
  if (i < line.size() && line[i] == 'R') {
    f.rtr = true;
    ++i;
    if (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i])) != 0) {
      f.dlc = static_cast<std::uint8_t>(line[i] - '0');
      ++i;
    }
    if (i != line.size() || f.dlc > 8U) {
      return "malformed remote frame";
    }
    return "";
  }
  std::uint8_t n = 0;
  while (i < line.size()) {
    if (line[i] == '.') {  // cansend's optional byte separator
      ++i;
      continue;
    }
    if (i + 1 >= line.size()) {
      return "odd number of hex digits in the data";
    }
    const int hi = hexDigit(line[i]);
    const int lo = hexDigit(line[i + 1]);
    if (hi < 0 || lo < 0) {
      return "the data is not hexadecimal";
    }
    if (n >= 8U) {
      return "more than 8 data bytes in a classic CAN frame";
    }
    f.data[n++] = static_cast<std::uint8_t>((hi << 4) | lo);
    i += 2;
  }
  f.dlc = n;
  return "";
}

bool looksLikeCandump(const std::string& text) {
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) {
      end = text.size();
    }
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') {
      line.pop_back();
    }
    if (!line.empty()) {
      CandumpRecord r;
      return parseCandumpLine(line, r).empty();
    }
    start = end + 1;
  }
  return false;
}

bool nextRecordingLine(io::LineReader& in, const std::string& name, std::string& line, std::uint64_t& lineNo,
                       std::string& err) {
  const io::LineReader::Status st = in.next(line);
  if (st == io::LineReader::Status::End) {
    return false;
  }
  ++lineNo;
  if (st == io::LineReader::Status::TooLong) {
    err = name + ":" + std::to_string(lineNo) + ": line longer than " + std::to_string(io::LineReader::kMaxLineBytes) +
          " bytes: not a candump -L recording";
    return false;
  }
  if (st == io::LineReader::Status::ReadError) {
    err = name + ": read error";
    return false;
  }
  return true;
}

}  // namespace rwtacho::can
