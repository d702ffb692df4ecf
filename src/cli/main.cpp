// rwtacho: the project's one command-line tool.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "rwtacho/io/interrupt_cleanup.hpp"

namespace {
const char* kUsage =
    "usage: rwtacho <command> [options]\n"
    "\n"
    "commands:\n"
    "  simulate   simulate a reaction wheel's tacho and write a count log (CSV)\n"
    "  analyze    compare the pulse-count model with a count log, locate and diagnose failures\n"
    "  demo       the whole loop on the embedded default configuration: a simulated wheel with a\n"
    "             hidden effect, the flight core counting it, the analysis naming the effect\n"
    "  wheel      the simulated wheel on a CAN bus (SocketCAN): its tacho counter in frames\n"
    "  fsw        the flight node on a CAN bus: the flight core, the monitor, telemetry frames\n"
    "  record     write the bus in the candump -L format; --decode: a log into a count log\n"
    "\n"
    "rwtacho <command> --help shows each command's options.\n";
}  // namespace

int main(int argc, char** argv) {
  // Ctrl-C or SIGTERM: the outputs stay as they were and no temporary file is left behind
  rwtacho::io::removeTemporariesOnInterrupt();
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string cmd = argv[1];
  if (cmd == "--version") {
    std::puts("rwtacho 0.1.0");
    return 0;
  }
  if (cmd == "simulate") {
    return rwtacho::cli::cmdSimulate(argc, argv);
  }
  if (cmd == "analyze") {
    return rwtacho::cli::cmdAnalyze(argc, argv);
  }
  if (cmd == "demo") {
    return rwtacho::cli::cmdDemo(argc, argv);
  }
  if (cmd == "wheel" || cmd == "fsw" || cmd == "record") {
    return cmd == "wheel" ? rwtacho::cli::cmdWheel(argc, argv)
                          : (cmd == "fsw" ? rwtacho::cli::cmdFsw(argc, argv) : rwtacho::cli::cmdRecord(argc, argv));
  }
  std::fprintf(stderr, "rwtacho: error: unknown command '%s'\n\n%s", cmd.c_str(), kUsage);
  return 2;
}
