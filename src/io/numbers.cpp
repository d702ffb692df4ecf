#include "rwtacho/io/numbers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace rwtacho::io {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) {
    return "";
  }
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool parseReal(const std::string& s0, double& out) {
  const std::string s = trim(s0);
  if (s.empty()) {
    return false;
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  // the whole string: "1\0junk" (a NUL inside outside input) is not the number 1
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) {
    return false;
  }
  out = v;
  return true;
}

bool parseInteger(const std::string& s0, std::int64_t& out) {
  const std::string s = trim(s0);
  if (s.empty()) {
    return false;
  }
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) {
    return false;
  }
  out = v;
  return true;
}

bool parseRealList(const std::string& s, char separator, std::vector<double>& out) {
  out.clear();
  if (trim(s).empty()) {
    return false;
  }
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, separator)) {
    double v = 0.0;
    if (!parseReal(item, v)) {
      return false;
    }
    out.push_back(v);
  }
  // "1;2;" leaves a trailing empty element that getline drops: reject it explicitly
  return !s.empty() && s.back() != separator;
}

std::string formatReal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace rwtacho::io
