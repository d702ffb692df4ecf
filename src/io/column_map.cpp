#include "rwtacho/io/column_map.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <sys/stat.h>

#include "rwtacho/io/message_text.hpp"
#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxCount = 9007199254740992.0;  // 2^53: every whole number up to it is exact in a double

// unit -> factor into the contract's unit, per target
bool unitScale(const std::string& target, const std::string& unit, double& scale, bool& cumulative) {
  static const std::map<std::string, std::map<std::string, double>> units = {
      {"t", {{"", 1.0}, {"s", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}, {"min", 60.0}}},
      {"count", {{"", 1.0}, {"pulses", 1.0}, {"cumulative", 1.0}}},
      {"ref_rpm",
       {{"", 1.0},
        {"rpm", 1.0},
        {"rad/s", 60.0 / (2.0 * kPi)},
        {"deg/s", 60.0 / 360.0},
        {"rev/s", 60.0},
        {"Hz", 60.0}}},
  };
  const auto& table = units.at(target);
  const auto it = table.find(unit);
  if (it == table.end()) {
    return false;
  }
  scale = it->second;
  cumulative = unit == "cumulative";
  return true;
}

std::string unitList(const std::string& target) {
  if (target == "t") {
    return "s, ms, us, ns, min";
  }
  if (target == "count") {
    return "pulses, cumulative";
  }
  return "rpm, rad/s, deg/s, rev/s, Hz";
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto at = line.find(sep, start);
    out.push_back(trim(line.substr(start, at == std::string::npos ? std::string::npos : at - start)));
    if (at == std::string::npos) {
      return out;
    }
    start = at + 1;
  }
}

// A header field may be quoted ("time_s"); numbers never are in the formats we read.
std::string unquote(const std::string& s) {
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    return s.substr(1, s.size() - 2);
  }
  return s;
}

}  // namespace

const ColumnMapping::Item* ColumnMapping::find(const std::string& target) const {
  for (const Item& i : items) {
    if (i.target == target) {
      return &i;
    }
  }
  return nullptr;
}

std::string parseColumnMapping(const std::string& spec, ColumnMapping& out) {
  out = ColumnMapping{};
  // every piece of the mapping or the export a message quotes goes through forMessage: one
  // printable line of bounded length whatever bytes they hold
  const std::string what = "--columns '" + forMessage(spec) + "': ";
  if (trim(spec).empty()) {
    return what + "empty mapping (expected t=COLUMN,count=COLUMN[,ref_rpm=COLUMN[:UNIT]])";
  }
  for (const std::string& itemText : split(spec, ',')) {
    const auto eq = itemText.find('=');
    if (eq == std::string::npos) {
      return what + "item '" + forMessage(itemText) + "' is not TARGET=COLUMN[:UNIT]";
    }
    ColumnMapping::Item it;
    it.target = trim(itemText.substr(0, eq));
    std::string rhs = trim(itemText.substr(eq + 1));
    const auto colon = rhs.rfind(':');
    if (colon != std::string::npos) {
      it.unit = trim(rhs.substr(colon + 1));
      rhs = trim(rhs.substr(0, colon));
    }
    it.source = rhs;
    if (it.target != "t" && it.target != "count" && it.target != "ref_rpm") {
      return what + "unknown target '" + forMessage(it.target) + "' (the count log's columns are t, count, ref_rpm)";
    }
    if (it.source.empty()) {
      return what + it.target + " has no source column";
    }
    if (out.find(it.target) != nullptr) {
      return what + it.target + " is mapped twice";
    }
    if (!unitScale(it.target, it.unit, it.scale, it.cumulative)) {
      return what + "unit '" + forMessage(it.unit) + "' of " + it.target + " is not one of " + unitList(it.target);
    }
    out.items.push_back(it);
  }
  if (out.find("t") == nullptr || out.find("count") == nullptr) {
    return what + "t and count must both be mapped (e.g. t=time_s,count=pulses)";
  }
  return "";
}

std::string parseMappedLog(const std::string& text, const std::string& name, const ColumnMapping& map, CountLog& out) {
  out = CountLog{};
  std::istringstream in(text);
  std::string raw;
  std::size_t lineNo = 0;
  bool haveHeader = false;
  char sep = ',';
  std::map<std::string, std::size_t> col;  // target -> field index
  std::size_t nFields = 0;
  bool haveBase = false;
  double counterBase = 0.0;
  auto at = [&](std::size_t l) { return name + ":" + std::to_string(l) + ": "; };
  while (std::getline(in, raw)) {
    ++lineNo;
    std::string line = trim(raw);
    if (lineNo == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) {
      line = trim(line.substr(3));
    }
    if (line.empty() || line[0] == '#') {
      continue;
    }
    if (!haveHeader) {
      if (line.find(',') == std::string::npos) {
        sep = line.find(';') != std::string::npos ? ';' : line.find('\t') != std::string::npos ? '\t' : ',';
      }
      std::vector<std::string> names = split(line, sep);
      for (auto& n : names) {
        n = unquote(n);
      }
      // the export's columns for the message, cut like a capture's channel list (logic_trace.cpp)
      constexpr std::size_t kListMax = 320;
      std::string list;
      for (std::size_t i = 0; i < names.size(); ++i) {
        const std::string item = (i == 0 ? "'" : ", '") + forMessage(names[i]) + "'";
        if (i > 0 && list.size() + item.size() > kListMax) {
          list += ", ... " + std::to_string(names.size()) + " columns in all";
          break;
        }
        list += item;
      }
      for (const auto& item : map.items) {
        bool found = false;
        for (std::size_t i = 0; i < names.size(); ++i) {
          if (names[i] == item.source) {
            if (found) {
              return at(lineNo) + "column '" + forMessage(item.source) + "' appears twice in the header line";
            }
            col[item.target] = i;
            found = true;
          }
        }
        if (!found) {
          return at(lineNo) + "no column '" + forMessage(item.source) + "' (mapped to " + item.target +
                 ") in the header line; the export's columns are " + list;
        }
      }
      nFields = names.size();
      haveHeader = true;
      continue;
    }
    const std::vector<std::string> f = split(line, sep);
    if (f.size() != nFields) {
      return at(lineNo) + "expected " + std::to_string(nFields) + " fields, got " + std::to_string(f.size());
    }
    double v[3] = {0.0, 0.0, 0.0};
    const char* targets[3] = {"t", "count", "ref_rpm"};
    for (int k = 0; k < 3; ++k) {
      const ColumnMapping::Item* item = map.find(targets[k]);
      if (item == nullptr) {
        continue;
      }
      const std::string& s = f[col[targets[k]]];
      if (!parseReal(s, v[k])) {
        return at(lineNo) + "column '" + forMessage(item->source) + "' (" + targets[k] + "): '" + forMessage(s) +
               "' is not a number";
      }
      v[k] *= item->scale;
    }
    const ColumnMapping::Item* countItem = map.find("count");
    double c = v[1];
    if (countItem->cumulative) {
      if (!haveBase) {
        haveBase = true;
        counterBase = v[1];
        continue;  // the first reading only sets the counter's start
      }
      c = v[1] - counterBase;
      counterBase = v[1];
      if (c < 0.0) {
        return at(lineNo) + "the cumulative counter '" + forMessage(countItem->source) + "' goes back by " +
               formatReal(-c) + " (a counter that wraps or was reset?)";
      }
    }
    if (c < 0.0 || c != std::floor(c)) {
      return at(lineNo) + "count from column '" + forMessage(countItem->source) + "' is " + formatReal(c) +
             ", not a whole non-negative number of pulses";
    }
    if (c > kMaxCount) {  // the cast below would be undefined
      return at(lineNo) + "count from column '" + forMessage(countItem->source) + "' is " + formatReal(c) +
             ", more pulses than a count log holds (2^53)";
    }
    if (!out.t.empty() && !(v[0] > out.t.back())) {
      return at(lineNo) + "time does not increase (t = " + formatReal(v[0]) + " s after " + formatReal(out.t.back()) +
             " s; check the unit of t)";
    }
    out.t.push_back(v[0]);
    out.count.push_back(static_cast<std::int64_t>(c));
    if (map.find("ref_rpm") != nullptr) {
      out.refRpm.push_back(v[2]);
    }
  }
  if (!haveHeader) {
    return name + ": empty export: no header line naming the columns";
  }
  if (out.t.empty()) {
    return name + ": no data rows after the header line";
  }
  std::string mapping;
  for (const auto& item : map.items) {
    mapping +=
        (mapping.empty() ? "" : ",") + item.target + "=" + item.source + (item.unit.empty() ? "" : ":" + item.unit);
  }
  out.metadata["columns"] = mapping;
  return "";
}

std::string readMappedLog(const std::string& path, const ColumnMapping& map, CountLog& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return path + ": is a directory, not a telemetry export";
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return path + ": cannot open file";
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  return in.bad() ? path + ": read error" : parseMappedLog(ss.str(), path, map, out);
}

}  // namespace rwtacho::io
