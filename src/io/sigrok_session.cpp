#include "rwtacho/io/sigrok_session.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "rwtacho/io/message_text.hpp"
#include "rwtacho/io/numbers.hpp"
#include "rwtacho/io/zip_archive.hpp"

namespace rwtacho::io {

namespace {

using Section = std::map<std::string, std::string>;

// The metadata INI: "[section]" lines and "key=value" lines (spaces around '=' ignored).
std::string parseIni(const std::string& text, const std::string& where, std::map<std::string, Section>& out) {
  std::istringstream in(text);
  std::string raw;
  std::string section;
  std::size_t lineNo = 0;
  while (std::getline(in, raw)) {
    ++lineNo;
    const std::string line = trim(raw);  // also drops a '\r' of CRLF ends
    if (line.empty() || line[0] == '#') {
      continue;
    }
    if (line.front() == '[') {
      if (line.back() != ']') {
        return where + ":" + std::to_string(lineNo) + ": malformed section line '" + forMessage(line) + "'";
      }
      section = line.substr(1, line.size() - 2);
      out[section];
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos || section.empty()) {
      return where + ":" + std::to_string(lineNo) + ": expected 'key=value' inside a [section], got '" +
             forMessage(line) + "'";
    }
    out[section][trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
  }
  return "";
}

}  // namespace

bool parseSampleRate(const std::string& text, double& hz) {
  std::string s = trim(text);
  if (s.size() >= 2 && (s.compare(s.size() - 2, 2, "Hz") == 0 || s.compare(s.size() - 2, 2, "hz") == 0)) {
    s = trim(s.substr(0, s.size() - 2));
  }
  double scale = 1.0;
  if (!s.empty()) {
    switch (s.back()) {
      case 'k':
      case 'K': scale = 1e3; break;
      case 'M': scale = 1e6; break;
      case 'G': scale = 1e9; break;
      default: break;
    }
    if (scale != 1.0) {
      s = trim(s.substr(0, s.size() - 1));
    }
  }
  double v = 0.0;
  if (!parseReal(s, v) || !(v > 0.0)) {
    return false;
  }
  hz = v * scale;
  return true;
}

std::string parseSigrokSession(std::string bytes, const std::string& name, const std::string& channel,
                               LogicTrace& out) {
  out = LogicTrace{};
  out.format = "sigrok session";
  ZipArchive zip;
  std::string err = zip.open(std::move(bytes), name);
  if (!err.empty()) {
    return err;
  }
  if (!zip.has("version") || !zip.has("metadata")) {
    return name + ": a ZIP archive but not a sigrok session (no 'version' and 'metadata' members)";
  }
  std::string text;
  if (!(err = zip.extract("version", text)).empty()) {
    return err;
  }
  const std::string version = trim(text);
  if (version != "1" && version != "2") {
    return name + ": sigrok session format version '" + forMessage(version) +
           "' is not supported (this reader knows 1 and 2)";
  }
  if (!(err = zip.extract("metadata", text)).empty()) {
    return err;
  }
  std::map<std::string, Section> ini;
  if (!(err = parseIni(text, name + ": metadata", ini)).empty()) {
    return err;
  }
  const Section* dev = nullptr;
  for (const auto& [sec, kv] : ini) {
    if (sec.rfind("device ", 0) == 0 && kv.count("capturefile") != 0) {
      dev = &kv;
      break;
    }
  }
  if (dev == nullptr) {
    return name + ": metadata has no [device N] section with a capturefile: the session holds no logic data";
  }
  auto get = [&](const std::string& key) {
    const auto it = dev->find(key);
    return it == dev->end() ? std::string() : it->second;
  };
  double rateHz = 0.0;
  if (!parseSampleRate(get("samplerate"), rateHz)) {
    return name + ": metadata: samplerate '" + forMessage(get("samplerate")) + "' is missing or not a sample rate";
  }
  std::int64_t unitsize = 0;
  if (!parseInteger(get("unitsize"), unitsize) || unitsize < 1 || unitsize > 8) {
    return name + ": metadata: unitsize '" + forMessage(get("unitsize")) + "' must be 1..8 bytes per sample";
  }
  // the enabled channels, in probe-number order: the k-th is bit k of a sample
  std::map<std::int64_t, std::string> probes;
  for (const auto& [k, v] : *dev) {
    std::int64_t n = 0;
    if (k.rfind("probe", 0) == 0 && parseInteger(k.substr(5), n) && n >= 1) {
      probes[n] = v;
    }
  }
  if (probes.size() > static_cast<std::size_t>(unitsize) * 8U) {
    return name + ": metadata lists " + std::to_string(probes.size()) + " logic channels for unitsize " +
           std::to_string(unitsize) + " (at most " + std::to_string(unitsize * 8) + ")";
  }
  for (const auto& [n, v] : probes) {
    out.channels.push_back(v);
  }
  std::size_t bit = 0;
  if (!(err = selectChannel(out.channels, channel, bit)).empty()) {
    return name + ": " + err;
  }
  out.channel = out.channels[bit];
  // the sample members: capturefile-1, -2, ... (version 2) or capturefile itself (version 1)
  const std::string base = get("capturefile");
  std::vector<std::string> members;
  for (int chunk = 1; zip.has(base + "-" + std::to_string(chunk)); ++chunk) {
    members.push_back(base + "-" + std::to_string(chunk));
  }
  if (members.empty() && zip.has(base)) {
    members.push_back(base);
  }
  if (members.empty()) {
    return name + ": no sample data (no member '" + forMessage(base + "-1") + "' or '" + forMessage(base) +
           "' in the archive)";
  }
  const auto us = static_cast<std::size_t>(unitsize);
  std::int64_t sample = 0;
  int level = -1;
  for (const std::string& m : members) {
    if (!(err = zip.extract(m, text)).empty()) {
      return err;
    }
    if (text.size() % us != 0) {
      return name + ": member " + m + ": " + std::to_string(text.size()) + " bytes is not a whole number of " +
             std::to_string(us) + "-byte samples (truncated?)";
    }
    const std::size_t byteInSample = bit / 8U;
    const unsigned mask = 1U << (bit % 8U);
    for (std::size_t at = byteInSample; at < text.size(); at += us, ++sample) {
      const int v = (static_cast<unsigned char>(text[at]) & mask) != 0U ? 1 : 0;
      if (level < 0) {
        out.initialLevel = v;
      } else if (v != level) {
        (v == 1 ? out.rising : out.falling).push_back(sample);
      }
      level = v;
    }
  }
  if (sample == 0) {
    return name + ": the capture holds no samples";
  }
  out.tickSec = 1.0 / rateHz;
  out.startTick = 0;
  out.endTick = sample - 1;
  std::ostringstream d;
  d << "sigrok session v" << version << ", samplerate " << get("samplerate") << ", " << sample << " samples, "
    << out.channels.size() << " logic channels";
  out.description = d.str();
  return "";
}

std::string readSigrokSession(const std::string& path, const std::string& channel, LogicTrace& out) {
  std::string bytes;
  const std::string err = readCaptureBytes(path, bytes);
  if (!err.empty()) {
    return err;
  }
  return parseSigrokSession(bytes, path, channel, out);
}

}  // namespace rwtacho::io
