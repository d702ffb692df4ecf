#include "rwtacho/io/csv.hpp"

#include <fstream>

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trim(cur));
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  out.push_back(trim(cur));
  return out;
}

std::string readXyTable(const std::string& path, std::vector<std::pair<double, double>>& out, const std::string& xName,
                        const std::string& yName) {
  out.clear();
  std::ifstream in(path);
  if (!in) {
    return path + ": cannot open file";
  }
  std::string line;
  std::size_t lineNo = 0;
  bool sawData = false;
  while (std::getline(in, line)) {
    ++lineNo;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') {
      continue;
    }
    const auto f = splitCsvLine(t);
    double x = 0.0;
    double y = 0.0;
    const bool numeric = f.size() >= 2 && parseReal(f[0], x) && parseReal(f[1], y);
    if (!numeric) {
      if (!sawData && out.empty() && f.size() >= 2 && !parseReal(f[0], x)) {
        sawData = true;  // a header line such as "t,rpm"
        continue;
      }
      return path + ":" + std::to_string(lineNo) + ": expected two numbers '" + xName + "," + yName + "', got '" + t +
             "'";
    }
    sawData = true;
    if (!out.empty() && x <= out.back().first) {
      return path + ":" + std::to_string(lineNo) + ": " + xName + " must increase (" + formatReal(x) + " after " +
             formatReal(out.back().first) + ")";
    }
    out.emplace_back(x, y);
  }
  if (out.empty()) {
    return path + ": no data rows";
  }
  return "";
}

}  // namespace rwtacho::io
