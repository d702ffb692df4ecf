#include "rwtacho/io/count_log.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sys/stat.h>

#include "rwtacho/io/atomic_file.hpp"
#include "rwtacho/io/csv.hpp"
#include "rwtacho/io/line_reader.hpp"
#include "rwtacho/io/message_text.hpp"
#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

namespace {

constexpr double kMaxCount = 9.0e15;  // exact in a double, and far beyond any counter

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

bool isKnownKey(const std::string& k) { return k == "pulses_per_rev" || k == "ts"; }

// "# ts 0.1" or "# pulses_per_rev=18": a known key and a number without the ':' -> the key.
// Anything else (prose such as "# ts were logged by ...") is an ordinary comment -> "".
std::string malformedKnownKey(const std::string& line) {
  const std::string body = trim(line.substr(1));
  for (const char* key : {"pulses_per_rev", "ts"}) {
    const std::string k = key;
    if (body.compare(0, k.size(), k) != 0 || body.size() == k.size()) {
      continue;
    }
    std::string rest = body.substr(k.size());
    if (rest[0] != ' ' && rest[0] != '\t' && rest[0] != '=') {
      continue;  // a longer word such as "tsample"
    }
    rest = trim(rest);
    if (!rest.empty() && rest[0] == '=') {
      rest = rest.substr(1);
    }
    double v = 0.0;
    if (parseReal(rest, v)) {
      return k;
    }
  }
  return "";
}

}  // namespace

namespace {

std::string parseLines(LineReader& in, const std::string& name, CountLog& out) {
  out = CountLog{};
  std::string raw;
  std::size_t lineNo = 0;
  int colT = -1;
  int colCount = -1;
  int colRef = -1;
  std::vector<int> colExtra;
  std::size_t nCols = 0;
  bool haveColumns = false;
  std::map<std::string, std::size_t> knownLine;  // where each known key was given
  for (;;) {
    const LineReader::Status st = in.next(raw);
    if (st == LineReader::Status::End) {
      break;
    }
    ++lineNo;
    if (st == LineReader::Status::TooLong) {
      return at(name, lineNo) + "line longer than " + std::to_string(LineReader::kMaxLineBytes) +
             " bytes: not a count log (a binary file?)";
    }
    if (st == LineReader::Status::ReadError) {
      return at(name, lineNo) + "read error";
    }
    if (raw.find('\0') != std::string::npos) {
      return at(name, lineNo) + "contains a NUL byte: a binary file, not a count log (CSV text)";
    }
    const std::string line = trim(raw);
    if (line.empty()) {
      continue;
    }
    if (line[0] == '#') {
      std::string key;
      std::string value;
      const bool pair = headerPair(line, key, value);
      if (!pair && !malformedKnownKey(line).empty()) {
        return at(name, lineNo) + "malformed header line '" + forMessage(line) + "': expected '# " +
               malformedKnownKey(line) + ": VALUE'";
      }
      if (!pair) {
        continue;  // a comment
      }
      if (haveColumns) {
        if (isKnownKey(key)) {
          return at(name, lineNo) + "header '" + key + "' after the column line (headers come first)";
        }
        continue;  // a comment between data rows that happens to contain ':'
      }
      if (isKnownKey(key) && knownLine.count(key) != 0) {
        return at(name, lineNo) + key + " given twice (first on line " + std::to_string(knownLine[key]) + ")";
      }
      out.metadata[key] = value;
      if (key == "pulses_per_rev") {
        std::int64_t p = 0;
        if (!parseInteger(value, p) || p < 1 || p > 1024) {
          return at(name, lineNo) + "pulses_per_rev must be an integer 1..1024, got '" + forMessage(value) + "'";
        }
        out.pulsesPerRev = static_cast<int>(p);
        knownLine[key] = lineNo;
      } else if (key == "ts") {
        double ts = 0.0;
        if (!parseReal(value, ts) || !(ts > 0.0)) {
          return at(name, lineNo) + "ts must be a positive number of seconds, got '" + forMessage(value) + "'";
        }
        out.tsSec = ts;
        knownLine[key] = lineNo;
      }
      continue;
    }
    const std::vector<std::string> f = splitCsvLine(line);
    if (!haveColumns) {
      std::set<std::string> seen;  // a set: a column line of 10^5 names must not take 10^10 compares
      for (std::size_t i = 0; i < f.size(); ++i) {
        const std::string& c = f[i];
        if (!c.empty() && !seen.insert(c).second) {
          return at(name, lineNo) + "column '" + forMessage(c) + "' appears twice in the column line";
        }
        if (c == "t") {
          colT = static_cast<int>(i);
        } else if (c == "count") {
          colCount = static_cast<int>(i);
        } else if (c == "ref_rpm") {
          colRef = static_cast<int>(i);
        } else {
          if (c.empty()) {
            return at(name, lineNo) + "empty column name in the column line '" + forMessage(line) + "'";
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
        return at(name, lineNo) + "the column line must name 't' and 'count' (got '" + forMessage(line) + "')";
      }
      nCols = f.size();
      out.extra.assign(colExtra.size(), {});
      out.extraText.assign(colExtra.size(), {});
      haveColumns = true;
      continue;
    }
    if (f.size() != nCols) {
      return at(name, lineNo) + "expected " + std::to_string(nCols) + " fields, got " + std::to_string(f.size());
    }
    double t = 0.0;
    if (!parseReal(f[static_cast<std::size_t>(colT)], t)) {
      return at(name, lineNo) + "t '" + forMessage(f[static_cast<std::size_t>(colT)]) + "' is not a number";
    }
    double cReal = 0.0;
    const std::string& cText = f[static_cast<std::size_t>(colCount)];
    if (!parseReal(cText, cReal)) {
      return at(name, lineNo) + "count '" + forMessage(cText) + "' is not a number";
    }
    if (cReal < 0.0) {
      return at(name, lineNo) + "count " + forMessage(cText) + " is negative";
    }
    if (cReal != std::floor(cReal)) {
      return at(name, lineNo) + "count " + forMessage(cText) + " is not a whole number of pulses";
    }
    if (cReal > kMaxCount) {
      return at(name, lineNo) + "count " + forMessage(cText) + " is too large (at most 9e15)";
    }
    if (!out.t.empty() && !(t > out.t.back())) {
      return at(name, lineNo) + "time does not increase (t=" + forMessage(f[static_cast<std::size_t>(colT)]) +
             " after " + formatReal(out.t.back()) + ")";
    }
    out.t.push_back(t);
    out.count.push_back(static_cast<std::int64_t>(cReal));
    if (colRef >= 0) {
      double r = 0.0;
      if (!parseReal(f[static_cast<std::size_t>(colRef)], r)) {
        return at(name, lineNo) + "ref_rpm '" + forMessage(f[static_cast<std::size_t>(colRef)]) + "' is not a number";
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
      out.extraText[k].push_back(s);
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

}  // namespace

std::string parseCountLog(const std::string& text, const std::string& name, CountLog& out) {
  LineReader in(text);
  return parseLines(in, name, out);
}

std::string readCountLog(const std::string& path, CountLog& out) {
  out = CountLog{};
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return path + ": is a directory, not a count log";
  }
  // streamed line by line: memory is the log's data, not its text (a 10-million-sample log)
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return path + ": cannot open file";
  }
  LineReader in(f);
  std::string err = parseLines(in, path, out);
  std::fclose(f);
  if (!err.empty()) {
    out = CountLog{};
  }
  return err;
}

int timeDecimals(double tsSec) {
  if (!(tsSec > 0.0) || !std::isfinite(tsSec)) {
    return 6;
  }
  // one unit of the last decimal at most 1e-4 Ts, never fewer than the contract's 6
  const int d = static_cast<int>(std::ceil(-std::log10(tsSec * 1e-4) - 1e-9));
  return std::min(17, std::max(6, d));
}

std::string writeCountLog(std::FILE* f, const CountLog& log, const std::string& name) {
  if (!log.refRpm.empty() && log.refRpm.size() != log.size()) {
    return name + ": ref_rpm has " + std::to_string(log.refRpm.size()) + " values for " + std::to_string(log.size()) +
           " samples";
  }
  if (log.count.size() != log.size() || log.extra.size() != log.extraColumns.size()) {
    return name + ": inconsistent count log (column sizes differ)";
  }
  for (const auto& col : log.extra) {
    if (col.size() != log.size()) {
      return name + ": an extra column has the wrong number of values";
    }
  }
  double ts = log.tsSec.value_or(0.0);
  if (!log.tsSec && log.size() >= 2) {
    ts = log.t[1] - log.t[0];
  }
  const int decimals = timeDecimals(ts);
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
  const bool haveText = log.extraText.size() == log.extra.size();
  double prevWritten = -HUGE_VAL;
  for (std::size_t i = 0; i < log.size(); ++i) {
    // t with the contract's decimals, unless that would not read back increasing (times closer
    // than the decimals resolve, e.g. a log read from outside): then the exact shortest form
    char tText[400];
    std::snprintf(tText, sizeof tText, "%.*f", decimals, log.t[i]);
    double back = std::strtod(tText, nullptr);
    if (!(back > prevWritten)) {
      std::snprintf(tText, sizeof tText, "%.17g", log.t[i]);
      back = log.t[i];
    }
    prevWritten = back;
    std::fprintf(f, "%s,%lld", tText, static_cast<long long>(log.count[i]));
    if (log.hasRef()) {
      std::fprintf(f, ",%.6f", log.refRpm[i]);
    }
    for (std::size_t k = 0; k < log.extra.size(); ++k) {
      if (haveText && log.extraText[k].size() == log.size()) {
        std::fprintf(f, ",%s", log.extraText[k][i].c_str());
      } else {
        std::fprintf(f, ",%.10g", log.extra[k][i]);
      }
    }
    std::fputc('\n', f);
  }
  return std::ferror(f) == 0 ? "" : name + ": write failed (disk full?)";
}

std::string writeCountLog(const std::string& path, const CountLog& log) {
  AtomicFileWriter w(path);
  if (!w.error().empty()) {
    return w.error();
  }
  const std::string err = writeCountLog(w.file(), log, path);
  if (!err.empty()) {
    w.discard();
    return err;
  }
  return w.commit();
}

}  // namespace rwtacho::io
