#include "rwtacho/io/count_log.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "rwtacho/io/csv.hpp"
#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

namespace {

std::string at(const std::string& name, std::size_t line) { return name + ":" + std::to_string(line) + ": "; }

// "# key: value" -> key, value. Returns false for plain comments.
bool headerPair(const std::string& line, std::string& key, std::string& value) {
  std::string body = trim(line.substr(1));
  const auto colon = body.find(':');
  if (colon == std::string::npos) {
    return false;
  }
  key = trim(body.substr(0, colon));
  value = trim(body.substr(colon + 1));
  if (key.empty() || key.find(' ') != std::string::npos) {
    return false;
  }
  return true;
}

}  // namespace

std::string parseCountLog(const std::string& text, const std::string& name, CountLog& out) {
  out = CountLog{};
  std::istringstream in(text);
  std::string raw;
  std::size_t lineNo = 0;
  int colT = -1;
  int colCount = -1;
  int colRef = -1;
  std::vector<int> colExtra;
  std::size_t nCols = 0;
  bool haveColumns = false;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = trim(raw);
    if (line.empty()) {
      continue;
    }
    if (line[0] == '#') {
      if (haveColumns) {
        continue;  // a comment between data rows
      }
      std::string key;
      std::string value;
      if (!headerPair(line, key, value)) {
        continue;
      }
      out.metadata[key] = value;
      if (key == "pulses_per_rev") {
        std::int64_t p = 0;
        if (!parseInteger(value, p) || p < 1 || p > 1024) {
          return at(name, lineNo) + "pulses_per_rev must be an integer 1..1024, got '" + value + "'";
        }
        out.pulsesPerRev = static_cast<int>(p);
      } else if (key == "ts") {
        double ts = 0.0;
        if (!parseReal(value, ts) || !(ts > 0.0)) {
          return at(name, lineNo) + "ts must be a positive number of seconds, got '" + value + "'";
        }
        out.tsSec = ts;
      }
      continue;
    }
    const std::vector<std::string> f = splitCsvLine(line);
    if (!haveColumns) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        const std::string& c = f[i];
        if (c == "t") {
          colT = static_cast<int>(i);
        } else if (c == "count") {
          colCount = static_cast<int>(i);
        } else if (c == "ref_rpm") {
          colRef = static_cast<int>(i);
        } else {
          if (c.empty()) {
            return at(name, lineNo) + "empty column name in the column line '" + line + "'";
          }
          colExtra.push_back(static_cast<int>(i));
          out.extraColumns.push_back(c);
        }
      }
      if (colT < 0 || colCount < 0) {
        double dummy = 0.0;
        if (!f.empty() && parseReal(f[0], dummy)) {
          return at(name, lineNo) + "data before the column line; expected a line 't,count[,ref_rpm]' first";
        }
        return at(name, lineNo) + "the column line must name 't' and 'count' (got '" + line + "')";
      }
      nCols = f.size();
      out.extra.assign(colExtra.size(), {});
      haveColumns = true;
      continue;
    }
    if (f.size() != nCols) {
      return at(name, lineNo) + "expected " + std::to_string(nCols) + " fields, got " + std::to_string(f.size());
    }
    double t = 0.0;
    if (!parseReal(f[static_cast<std::size_t>(colT)], t)) {
      return at(name, lineNo) + "t '" + f[static_cast<std::size_t>(colT)] + "' is not a number";
    }
    double cReal = 0.0;
    const std::string& cText = f[static_cast<std::size_t>(colCount)];
    if (!parseReal(cText, cReal)) {
      return at(name, lineNo) + "count '" + cText + "' is not a number";
    }
    if (cReal < 0.0) {
      return at(name, lineNo) + "count " + cText + " is negative";
    }
    if (cReal != std::floor(cReal) || cReal > 9.0e15) {
      return at(name, lineNo) + "count " + cText + " is not a whole number of pulses";
    }
    if (!out.t.empty() && !(t > out.t.back())) {
      return at(name, lineNo) + "time does not increase (t=" + f[static_cast<std::size_t>(colT)] + " after " +
             formatReal(out.t.back()) + ")";
    }
    out.t.push_back(t);
    out.count.push_back(static_cast<std::int64_t>(cReal));
    if (colRef >= 0) {
      double r = 0.0;
      if (!parseReal(f[static_cast<std::size_t>(colRef)], r)) {
        return at(name, lineNo) + "ref_rpm '" + f[static_cast<std::size_t>(colRef)] + "' is not a number";
      }
      out.refRpm.push_back(r);
    }
    for (std::size_t k = 0; k < colExtra.size(); ++k) {
      double v = NAN;
      const std::string& s = f[static_cast<std::size_t>(colExtra[k])];
      if (!s.empty() && !parseReal(s, v)) {
        v = NAN;  // extra columns are carried, not interpreted
      }
      out.extra[k].push_back(v);
    }
  }
  if (!haveColumns) {
    return name + ": empty log: no column line 't,count[,ref_rpm]' and no data";
  }
  if (out.t.empty()) {
    return name + ": no data rows after the column line";
  }
  return "";
}

std::string readCountLog(const std::string& path, CountLog& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return path + ": cannot open file";
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return parseCountLog(ss.str(), path, out);
}

std::string writeCountLog(const std::string& path, const CountLog& log) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    return path + ": cannot open for writing";
  }
  if (log.pulsesPerRev) {
    std::fprintf(f, "# pulses_per_rev: %d\n", *log.pulsesPerRev);
  }
  if (log.tsSec) {
    std::fprintf(f, "# ts: %s\n", formatReal(*log.tsSec).c_str());
  }
  for (const auto& [k, v] : log.metadata) {
    if (k != "pulses_per_rev" && k != "ts") {
      std::fprintf(f, "# %s: %s\n", k.c_str(), v.c_str());
    }
  }
  std::fprintf(f, "t,count%s", log.hasRef() ? ",ref_rpm" : "");
  for (const auto& c : log.extraColumns) {
    std::fprintf(f, ",%s", c.c_str());
  }
  std::fputc('\n', f);
  for (std::size_t i = 0; i < log.size(); ++i) {
    std::fprintf(f, "%.6f,%lld", log.t[i], static_cast<long long>(log.count[i]));
    if (log.hasRef()) {
      std::fprintf(f, ",%.6f", log.refRpm[i]);
    }
    for (const auto& col : log.extra) {
      std::fprintf(f, ",%.10g", col[i]);
    }
    std::fputc('\n', f);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    return path + ": write failed (disk full?)";
  }
  return "";
}

}  // namespace rwtacho::io
