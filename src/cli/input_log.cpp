#include "input_log.hpp"

#include <fstream>

#include "rwtacho/io/column_map.hpp"
#include "rwtacho/io/edge_counter.hpp"
#include "rwtacho/io/numbers.hpp"
#include "rwtacho/io/sigrok_session.hpp"
#include "rwtacho/io/vcd.hpp"

namespace rwtacho::cli {

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// sr: a ZIP archive ("PK\3\4"); vcd: the first word is a $keyword; else the CSV contract.
std::string detectFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[64] = {};
  in.read(head, sizeof head);
  const std::string h(head, static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  if (h.compare(0, 4, "PK\x03\x04") == 0 || endsWith(path, ".sr")) {
    return "sr";
  }
  const std::string t = io::trim(h);
  if ((!t.empty() && t[0] == '$') || endsWith(path, ".vcd")) {
    return "vcd";
  }
  return "csv";
}

}  // namespace

void addInputOptions(ArgParser& ap, InputOptions& o) {
  ap.text("--format", "csv|sr|vcd",
          "LOG's format: a count log (csv), a sigrok session (sr) or a VCD capture (vcd); default: from the "
          "file's content and extension",
          o.format);
  ap.text("--channel", "NAME|INDEX", "capture channel carrying the tacho pulses (name, or 0-based index)", o.channel);
  ap.text("--edges", "rising|falling|both", "capture edges counted as pulses (default rising)", o.edges);
  ap.real("--boundary-phase", "S", "capture: first sample boundary S seconds after the capture's start (default 0)",
          o.boundaryPhase);
  ap.text("--columns", "t=COL[:UNIT],count=COL[:UNIT][,ref_rpm=COL[:UNIT]]",
          "read a telemetry export with other column names and units (units: t s|ms|us|ns|min; count "
          "pulses|cumulative; ref_rpm rpm|rad/s|deg/s|rev/s|Hz)",
          o.columns);
  ap.text("--write-log", "FILE", "write the count log made from LOG (counted capture, mapped export) as CSV",
          o.writeLog);
}

std::string loadInputLog(const std::string& path, const InputOptions& o, std::optional<double> tsSec,
                         std::optional<std::int64_t> pulses, io::CountLog& log, std::string& note) {
  const std::string format = o.format.value_or(detectFormat(path));
  if (format != "csv" && format != "sr" && format != "vcd") {
    return "--format must be csv, sr or vcd (got '" + format + "')";
  }
  const bool capture = format != "csv";
  if (!capture && (o.channel || o.edges || o.boundaryPhase)) {
    return path + ": --channel, --edges and --boundary-phase apply to captures (.sr, .vcd), not to a CSV log";
  }
  if (capture && o.columns) {
    return path + ": --columns applies to a CSV telemetry export, not to a capture";
  }
  std::string err;
  if (!capture) {
    if (o.columns) {
      io::ColumnMapping map;
      err = io::parseColumnMapping(*o.columns, map);
      if (err.empty()) {
        err = io::readMappedLog(path, map, log);
      }
    } else {
      err = io::readCountLog(path, log);
    }
  } else {
    io::EdgeCountOptions eo;
    if (o.edges && !io::parseEdgePolarity(*o.edges, eo.polarity)) {
      return "--edges must be rising, falling or both (got '" + *o.edges + "')";
    }
    if (!tsSec) {
      return path + ": a capture is counted per sample: give --ts S (the sampling period to count with)";
    }
    eo.tsSec = *tsSec;
    eo.boundaryPhaseSec = o.boundaryPhase.value_or(0.0);
    io::LogicTrace trace;
    err = format == "sr" ? io::readSigrokSession(path, o.channel.value_or(""), trace)
                         : io::readVcd(path, o.channel.value_or(""), trace);
    if (err.empty()) {
      err = io::countEdges(trace, eo, log);
      if (!err.empty()) {
        err = path + ": " + err;
      } else {
        std::size_t edges = 0;
        for (auto c : log.count) {
          edges += static_cast<std::size_t>(c);
        }
        note += "note: " + path + ": " + trace.description + "; channel " + trace.channel + ", " +
                std::to_string(edges) + " " + io::edgePolarityName(eo.polarity) + " edges counted into " +
                std::to_string(log.size()) + " samples of Ts = " + io::formatReal(eo.tsSec) + " s\n";
      }
    }
  }
  if (!err.empty()) {
    return err;
  }
  if (o.writeLog) {
    io::CountLog copy = log;
    if (!copy.pulsesPerRev && pulses && *pulses >= 1 && *pulses <= 1024) {
      copy.pulsesPerRev = static_cast<int>(*pulses);
    }
    if (!copy.tsSec && tsSec && *tsSec > 0.0) {
      copy.tsSec = *tsSec;
    }
    err = io::writeCountLog(*o.writeLog, copy);
    if (!err.empty()) {
      return err;
    }
  }
  return "";
}

}  // namespace rwtacho::cli
