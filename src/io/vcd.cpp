#include "rwtacho/io/vcd.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <map>
#include <sstream>

#include "rwtacho/io/message_text.hpp"
#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

namespace {

struct Var {
  std::string id;
  std::string ref;     // the name without its range
  std::string scoped;  // scope.path.ref
  std::int64_t width = 1;
  std::int64_t msb = 0;
  std::int64_t lsb = 0;
  bool hasRange = false;
};

class Tokens {
 public:
  explicit Tokens(const std::string& t) : text_(t) {}
  /// The next whitespace-separated token, or "" at the end; line() is its line.
  std::string next() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) != 0) {
      line_ += text_[pos_] == '\n' ? 1U : 0U;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])) == 0) {
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }
  std::size_t line() const { return line_; }

 private:
  const std::string& text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

bool parseTimescale(const std::string& joined, double& sec) {
  std::size_t i = 0;
  while (i < joined.size() && std::isdigit(static_cast<unsigned char>(joined[i])) != 0) {
    ++i;
  }
  std::int64_t n = 0;
  if (!parseInteger(joined.substr(0, i), n) || (n != 1 && n != 10 && n != 100)) {
    return false;
  }
  static const std::map<std::string, double> units = {{"s", 1.0},   {"ms", 1e-3},  {"us", 1e-6},
                                                      {"ns", 1e-9}, {"ps", 1e-12}, {"fs", 1e-15}};
  const auto it = units.find(joined.substr(i));
  if (it == units.end()) {
    return false;
  }
  sec = static_cast<double>(n) * it->second;
  return true;
}

// "[7:0]" or "[3]" -> msb, lsb.
bool parseRange(const std::string& r, std::int64_t& msb, std::int64_t& lsb) {
  if (r.size() < 3 || r.front() != '[' || r.back() != ']') {
    return false;
  }
  const std::string body = r.substr(1, r.size() - 2);
  const auto colon = body.find(':');
  if (colon == std::string::npos) {
    return parseInteger(body, msb) && (lsb = msb, true);
  }
  return parseInteger(body.substr(0, colon), msb) && parseInteger(body.substr(colon + 1), lsb);
}

std::string displayName(const Var& v) {
  if (v.width == 1) {
    return v.ref;
  }
  return v.ref + "[" + std::to_string(v.msb) + ":" + std::to_string(v.lsb) + "]";
}

// The level (0, 1, -1 unknown) of bit `bit` of a vector value written MSB first.
int vectorBit(const std::string& value, const Var& v, std::int64_t bit) {
  const std::int64_t fromLeft = v.msb >= v.lsb ? v.msb - bit : bit - v.msb;
  const auto w = static_cast<std::int64_t>(v.width);
  const auto len = static_cast<std::int64_t>(value.size());
  char c = '0';
  if (fromLeft >= w - len) {
    c = value[static_cast<std::size_t>(fromLeft - (w - len))];
  } else if (value[0] == 'x' || value[0] == 'X' || value[0] == 'z' || value[0] == 'Z') {
    c = value[0];  // a short x or z value extends to the left with itself
  }
  return c == '0' ? 0 : c == '1' ? 1 : -1;
}

int scalarLevel(char c) { return c == '0' ? 0 : c == '1' ? 1 : -1; }

}  // namespace

std::string parseVcd(const std::string& text, const std::string& name, const std::string& channel, LogicTrace& out) {
  out = LogicTrace{};
  out.format = "VCD";
  Tokens tok(text);
  auto at = [&](std::size_t line) { return name + ":" + std::to_string(line) + ": "; };
  std::vector<std::string> scope;
  std::vector<Var> vars;
  double tickSec = 0.0;
  bool definitionsEnded = false;
  // ---- the header: declarations up to $enddefinitions
  for (std::string t = tok.next(); !t.empty(); t = tok.next()) {
    const std::size_t line = tok.line();
    if (t[0] != '$') {
      return at(line) + "unexpected '" + forMessage(t) + "' in the VCD header (expected a $keyword)";
    }
    std::vector<std::string> args;
    bool closed = false;
    for (std::string a = tok.next(); !a.empty(); a = tok.next()) {
      if (a == "$end") {
        closed = true;
        break;
      }
      args.push_back(a);
    }
    if (!closed) {
      return at(line) + forMessage(t) + " has no $end: the file is truncated";
    }
    if (t == "$timescale") {
      std::string joined;
      for (const auto& a : args) {
        joined += a;
      }
      if (!parseTimescale(joined, tickSec)) {
        return at(line) + "$timescale '" + forMessage(joined) + "' is not 1, 10 or 100 of s, ms, us, ns, ps or fs";
      }
    } else if (t == "$scope") {
      scope.push_back(args.size() >= 2 ? args[1] : "");
    } else if (t == "$upscope") {
      if (!scope.empty()) {
        scope.pop_back();
      }
    } else if (t == "$var") {
      Var v;
      if (args.size() < 4 || !parseInteger(args[1], v.width) || v.width < 1) {
        return at(line) + "malformed $var (expected '$var TYPE WIDTH ID NAME [RANGE] $end')";
      }
      v.id = args[2];
      v.ref = args[3];
      std::string range = args.size() >= 5 ? args[4] : "";
      const auto bracket = v.ref.find('[');
      if (bracket != std::string::npos) {
        range = v.ref.substr(bracket);
        v.ref = v.ref.substr(0, bracket);
      }
      if (v.ref.empty()) {
        return at(line) + "$var " + forMessage(v.id) + " has no name (only the bit range '" + forMessage(range) + "')";
      }
      v.msb = v.width - 1;
      v.lsb = 0;
      if (!range.empty() && v.width > 1) {
        if (!parseRange(range, v.msb, v.lsb)) {
          return at(line) + "malformed bit range '" + forMessage(range) + "' of $var " + forMessage(v.ref);
        }
        // the range must span exactly the declared width (a bit of a wider range would index past
        // the value); the difference is taken in uint64, exact for any hi >= lo
        const auto span =
            static_cast<std::uint64_t>(std::max(v.msb, v.lsb)) - static_cast<std::uint64_t>(std::min(v.msb, v.lsb));
        if (span != static_cast<std::uint64_t>(v.width - 1)) {
          return at(line) + "bit range '" + forMessage(range) + "' of $var " + forMessage(v.ref) + " spans " +
                 (span == UINT64_MAX ? std::string("2^64") : std::to_string(span + 1)) + " bits, but its width is " +
                 std::to_string(v.width);
        }
        v.hasRange = true;
      }
      for (const auto& s : scope) {
        v.scoped += s + ".";
      }
      v.scoped += v.ref;
      vars.push_back(v);
    } else if (t == "$enddefinitions") {
      definitionsEnded = true;
      break;
    }
    // $date, $version, $comment and others: nothing to keep
  }
  if (!definitionsEnded) {
    return name + ": no $enddefinitions: not a VCD file, or truncated in its header";
  }
  if (tickSec <= 0.0) {
    return name + ": no $timescale: the times of the changes are in unknown units";
  }
  // ---- choose the channel: a name, a scoped name, NAME[k] of a vector, or an index
  for (const Var& v : vars) {
    out.channels.push_back(displayName(v));
  }
  const Var* chosen = nullptr;
  std::int64_t bit = -1;
  for (const Var& v : vars) {
    if (v.ref == channel || v.scoped == channel || displayName(v) == channel) {
      chosen = &v;
      break;
    }
  }
  const auto open = channel.rfind('[');
  if (chosen == nullptr && open != std::string::npos && channel.back() == ']') {
    std::int64_t k = 0;
    const std::string base = channel.substr(0, open);
    if (parseInteger(channel.substr(open + 1, channel.size() - open - 2), k)) {
      for (const Var& v : vars) {
        if ((v.ref == base || v.scoped == base) && v.width > 1) {
          const std::int64_t lo = std::min(v.msb, v.lsb);
          const std::int64_t hi = std::max(v.msb, v.lsb);
          if (k < lo || k > hi) {
            return name + ": bit " + std::to_string(k) + " is outside " + forMessage(displayName(v));
          }
          chosen = &v;
          bit = k;
          break;
        }
      }
    }
  }
  if (chosen == nullptr) {
    std::size_t index = 0;
    const std::string err = selectChannel(out.channels, channel, index);
    if (!err.empty()) {
      return name + ": " + err;
    }
    chosen = &vars[index];
  }
  if (chosen->width > 1 && bit < 0) {
    return name + ": " + forMessage(displayName(*chosen)) + " is a " + std::to_string(chosen->width) +
           "-bit vector: choose one bit as " + forMessage(chosen->ref) + "[k]";
  }
  out.channel = bit >= 0 ? chosen->ref + "[" + std::to_string(bit) + "]" : displayName(*chosen);
  const std::string id = chosen->id;
  std::map<std::string, bool> known;
  for (const Var& v : vars) {
    known[v.id] = true;
  }
  // ---- the value changes
  std::int64_t now = 0;
  bool haveTime = false;
  int lastKnown = -1;
  auto apply = [&](int level) {
    if (level < 0) {
      return;
    }
    if (!haveTime) {
      // before the first #T every value holds at the first timestamp: the last one is the start level
      out.initialLevel = level;
      lastKnown = level;
      return;
    }
    if (lastKnown < 0 && now == out.startTick) {
      out.initialLevel = level;
    }
    if (lastKnown >= 0 && level != lastKnown) {
      // a change that undoes an edge of the same instant leaves no edge: the level at a time is
      // its last value there (a zero-width glitch has no order and no duration)
      std::vector<std::int64_t>& undone = level == 1 ? out.falling : out.rising;
      if (!undone.empty() && undone.back() == now) {
        undone.pop_back();
      } else {
        (level == 1 ? out.rising : out.falling).push_back(now);
      }
    }
    lastKnown = level;
  };
  for (std::string t = tok.next(); !t.empty(); t = tok.next()) {
    const std::size_t line = tok.line();
    const char c = t[0];
    if (c == '#') {
      std::int64_t v = 0;
      if (!parseInteger(t.substr(1), v) || v < 0) {
        return at(line) + "malformed time '" + forMessage(t) + "'";
      }
      if (haveTime && v < now) {
        return at(line) + "time goes back (#" + std::to_string(v) + " after #" + std::to_string(now) + ")";
      }
      if (!haveTime) {
        out.startTick = v;
      }
      now = v;
      haveTime = true;
      continue;
    }
    if (c == '$') {
      if (t == "$comment") {
        std::string a;
        while (!(a = tok.next()).empty() && a != "$end") {
        }
        if (a.empty()) {
          return at(line) + "$comment has no $end: the file is truncated";
        }
      }
      continue;  // $dumpvars, $dumpall, $dumpon, $dumpoff and their $end
    }
    if (c == '0' || c == '1' || c == 'x' || c == 'X' || c == 'z' || c == 'Z') {
      const std::string code = t.substr(1);
      if (code.empty()) {
        return at(line) + "value change '" + forMessage(t) + "' has no identifier";
      }
      if (known.count(code) == 0) {
        return at(line) + "value change for undeclared identifier '" + forMessage(code) + "'";
      }
      if (code == id) {
        apply(scalarLevel(c));
      }
      continue;
    }
    if (c == 'b' || c == 'B' || c == 'r' || c == 'R' || c == 's' || c == 'S') {
      const std::string code = tok.next();
      if (code.empty()) {
        return at(line) + "value '" + forMessage(t) + "' has no identifier: the file is truncated";
      }
      if (known.count(code) == 0) {
        return at(tok.line()) + "value change for undeclared identifier '" + forMessage(code) + "'";
      }
      if (code == id && (c == 'b' || c == 'B')) {
        const std::string value = t.substr(1);
        if (value.empty() || value.find_first_not_of("01xXzZ") != std::string::npos) {
          return at(line) + "malformed vector value '" + forMessage(t) + "'";
        }
        apply(chosen->width > 1 ? vectorBit(value, *chosen, bit) : scalarLevel(value.back()));
      }
      continue;
    }
    return at(line) + "unexpected '" + forMessage(t) + "' among the value changes";
  }
  if (!haveTime) {
    return name + ": no timestamps (#T): the dump holds no value changes";
  }
  out.tickSec = tickSec;
  out.endTick = now;
  std::ostringstream d;
  d << "VCD, timescale " << formatReal(tickSec) << " s, " << vars.size() << " variables";
  out.description = d.str();
  return "";
}

std::string readVcd(const std::string& path, const std::string& channel, LogicTrace& out) {
  std::string bytes;
  const std::string err = readCaptureBytes(path, bytes);
  if (!err.empty()) {
    return err;
  }
  return parseVcd(bytes, path, channel, out);
}

}  // namespace rwtacho::io
