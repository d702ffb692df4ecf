// Reading a telemetry export with its own column names and units as a count log, through a
// column mapping instead of editing the file:
//   --columns t=time_ms:ms,count=pulses,ref_rpm=wheel_speed:rad/s
// Each item is TARGET=SOURCE[:UNIT]: TARGET is a column of the count-log contract (t, count,
// ref_rpm), SOURCE a column name in the export's header line, UNIT converts it:
//   t        s (default), ms, us, ns, min
//   count    pulses (default: pulses in the sample), or cumulative (a running pulse counter:
//            each sample's count is the difference from the previous row, so the first row only
//            sets the start)
//   ref_rpm  rpm (default), rad/s, deg/s, rev/s, Hz (revolutions per second)
// The export: '#' lines are comments, the first other line names the columns, fields are
// separated by ',' (or ';' or a tab, when the header line has no comma). Unmapped columns are
// ignored. Errors name the problem: an unknown target or unit, a source column the export does
// not have (with the columns it has), a value that is not a number (FILE:LINE).
#pragma once

#include <string>
#include <vector>

#include "rwtacho/io/count_log.hpp"

namespace rwtacho::io {

struct ColumnMapping {
  struct Item {
    std::string target;  ///< t, count, ref_rpm
    std::string source;  ///< the export's column name
    std::string unit;    ///< as written ("" for the default)
    double scale = 1.0;  ///< multiplies the value into the contract's unit
    bool cumulative = false;
  };
  std::vector<Item> items;
  const Item* find(const std::string& target) const;
};

/// Parses "t=SRC[:UNIT],count=SRC[:UNIT][,ref_rpm=SRC[:UNIT]]". Returns "" or an error.
std::string parseColumnMapping(const std::string& spec, ColumnMapping& out);

/// Reads an export through the mapping. Returns "" or "FILE[:LINE]: problem".
std::string readMappedLog(const std::string& path, const ColumnMapping& map, CountLog& out);
std::string parseMappedLog(const std::string& text, const std::string& name, const ColumnMapping& map, CountLog& out);

}  // namespace rwtacho::io
