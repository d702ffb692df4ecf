// The signal tables of docs/can-protocol.md, generated from the protocol table like the DBC
// (tests/can checks the committed doc's generated section equals this).
#pragma once

#include <string>

namespace rwtacho::can {

std::string generateSignalTables();

}  // namespace rwtacho::can
