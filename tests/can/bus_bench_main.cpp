// can_bus_bench RPM TICKS PHASE_US SEED: writes to stdout the candump -L log of VM test 14's bus
// at RPM (tests/can/bus_bench.hpp; P 18, theta_e 1 deg, Ts 0.02 s) for TICKS ticks, the first
// edge PHASE_US after the wheel clock's origin, SEED for the wheel's and node's timing, with the
// set of tick TICKS / 2 lost (a gap). For check_vm14_evidence.sh.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bus_bench.hpp"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: can_bus_bench RPM TICKS PHASE_US SEED\n");
    return 2;
  }
  rwtacho::can::test::BusBench b;
  b.rpm = std::atof(argv[1]);
  const int ticks = std::atoi(argv[2]);
  b.firstEdgeUs = std::atof(argv[3]);
  b.seed = static_cast<std::uint32_t>(std::strtoul(argv[4], nullptr, 10));
  if (!(b.rpm > 10.0 && b.rpm < 6000.0) || ticks < 100 || ticks > 100000 || !(b.firstEdgeUs >= 0.0)) {
    std::fprintf(stderr, "can_bus_bench: RPM 10..6000, TICKS 100..100000, PHASE_US >= 0\n");
    return 2;
  }
  const std::string text = b.log(ticks, ticks / 2);
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size() ? 0 : 1;
}
