// rwtacho_dbcgen: prints the protocol's DBC, or with --markdown the signal tables of
// docs/can-protocol.md. Regenerate both after changing include/rwtacho/can/protocol.hpp:
//   build/host-release/src/can/rwtacho_dbcgen > docs/rwtacho.dbc
//   build/host-release/src/can/rwtacho_dbcgen --markdown   (paste between the doc's markers)
#include <cstdio>
#include <cstring>

#include "rwtacho/can/dbc_writer.hpp"
#include "rwtacho/can/doc_writer.hpp"

int main(int argc, char** argv) {
  const bool md = argc > 1 && std::strcmp(argv[1], "--markdown") == 0;
  const std::string text = md ? rwtacho::can::generateSignalTables() : rwtacho::can::generateDbc();
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size() ? 0 : 1;
}
