// A candump -L log of the bus, decoded into the count-log contract (io/count_log.hpp), so
// `rwtacho analyze` reads recorded bus traffic directly: every complete telemetry set of the
// flight node becomes one sample (t = sample_index * Ts, count = mcnt); P and Ts come from the
// FSW_CONFIG frames. What the bus lost or mangled is counted in the log's metadata, never hidden.
#pragma once

#include <string>

#include "rwtacho/io/count_log.hpp"

namespace rwtacho::can {

/// Decodes candump text (`name` for messages). Returns "" or "NAME:LINE: problem".
std::string countLogFromCandump(const std::string& text, const std::string& name, io::CountLog& out);

/// Reads `path` as a candump -L log when its content is one, as a count-log CSV otherwise.
std::string readCountLogAnyFormat(const std::string& path, io::CountLog& out);

}  // namespace rwtacho::can
