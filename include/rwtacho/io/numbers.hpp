// Strict number parsing and formatting used by every parser of the project.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rwtacho::io {

/// The whole string (spaces trimmed) is one finite number.
bool parseReal(const std::string& s, double& out);
bool parseInteger(const std::string& s, std::int64_t& out);
/// Elements separated by `separator`, each a finite number; no empty elements.
bool parseRealList(const std::string& s, char separator, std::vector<double>& out);
/// Enough digits to round-trip a measured value in logs and JSON (%.10g).
std::string formatReal(double v);
std::string trim(const std::string& s);

}  // namespace rwtacho::io
