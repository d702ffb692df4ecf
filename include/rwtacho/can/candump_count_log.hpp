// A candump -L log of the bus, decoded into the count-log contract (io/count_log.hpp), so
// `rwtacho analyze` reads recorded bus traffic directly: every complete telemetry set of the
// flight node becomes one sample (its boundaries placed by can/sample_boundaries.hpp); P and Ts
// come from the FSW_CONFIG frames. What the bus lost or mangled is counted in the log's metadata, never hidden.
#pragma once

#include <string>

#include "rwtacho/can/sample_boundaries.hpp"
#include "rwtacho/io/count_log.hpp"

namespace rwtacho::can {

/// Decodes candump text (`name` for messages). Returns "" or "NAME:LINE: problem".
/// `mode`: where the samples' boundaries go (can/sample_boundaries.hpp).
std::string countLogFromCandump(const std::string& text, const std::string& name, io::CountLog& out,
                                BoundaryMode mode = BoundaryMode::Auto);

/// Reads `path` as a candump -L log when its content is one, as a count-log CSV otherwise.
std::string readCountLogAnyFormat(const std::string& path, io::CountLog& out, BoundaryMode mode = BoundaryMode::Auto);

}  // namespace rwtacho::can
