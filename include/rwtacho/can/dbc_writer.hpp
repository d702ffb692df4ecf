// Writes the protocol table (can/protocol.hpp) as a DBC file, the format standard CAN tools
// (canmatrix, SavvyCAN, Wireshark's dissectors, Vector tools) read. docs/rwtacho.dbc is this
// output; tests/can checks that the committed file equals it.
#pragma once

#include <string>

namespace rwtacho::can {

std::string generateDbc();

}  // namespace rwtacho::can
