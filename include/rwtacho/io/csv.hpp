// Small, strict CSV reading shared by every parser of the project (count logs, speed profiles).
// Errors name the file, the line and the problem; nothing here throws or aborts.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rwtacho::io {

/// Splits one CSV line at commas (no quoting: the project's formats are numeric), trimming
/// spaces and a trailing '\r'.
std::vector<std::string> splitCsvLine(const std::string& line);

/// Reads a numeric table of (x, y) pairs, e.g. a speed profile "t,rpm". Lines starting with '#'
/// and blank lines are skipped; a first line whose fields are not numbers is taken as a header.
/// x must increase strictly. Returns "" or an error "FILE:LINE: problem".
std::string readXyTable(const std::string& path, std::vector<std::pair<double, double>>& out, const std::string& xName,
                        const std::string& yName);

}  // namespace rwtacho::io
