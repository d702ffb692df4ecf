// rwtacho_dbcgen: prints the protocol's DBC (regenerate docs/rwtacho.dbc with
//   build/host-release/src/can/rwtacho_dbcgen > docs/rwtacho.dbc).
#include <cstdio>

#include "rwtacho/can/dbc_writer.hpp"

int main() {
  const std::string dbc = rwtacho::can::generateDbc();
  return std::fwrite(dbc.data(), 1, dbc.size(), stdout) == dbc.size() ? 0 : 1;
}
