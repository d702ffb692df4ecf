// Markdown tables of every message and signal (can/doc_writer.hpp).
#include "rwtacho/can/doc_writer.hpp"

#include <cstdio>

#include "rwtacho/can/protocol.hpp"

namespace rwtacho::can {

std::string generateSignalTables() {
  std::string o;
  char buf[512];
  for (const MessageDef& m : kMessages) {
    const std::uint32_t id = frameId(m.msg, m.node);
    const char* sender = m.sender == Sender::Wheel ? "wheel" : m.sender == Sender::Fsw ? "flight node" : "ground";
    std::snprintf(buf, sizeof buf, "### %s: id 0x%03X, DLC %u, %s%s, from the %s\n\n%s.\n\n", m.name,
                  static_cast<unsigned>(id), m.dlc, m.cycleMs == 0U ? "on event" : "every ",
                  m.cycleMs == 0U ? "" : (std::to_string(m.cycleMs) + " ms").c_str(), sender, m.comment);
    o += buf;
    o += "| signal | bits | type | factor | unit | range (raw) | overflow | meaning |\n";
    o += "|---|---|---|---|---|---|---|---|\n";
    for (const SignalDef* sig : m.signals) {
      const SignalDef& s = *sig;
      const unsigned long long maxU = (1ULL << s.bits) - 1ULL;
      std::string range = s.isSigned ? "-" + std::to_string(1ULL << (s.bits - 1U)) + ".." +
                                           std::to_string((1ULL << (s.bits - 1U)) - 1ULL)
                                     : "0.." + std::to_string(maxU);
      std::snprintf(buf, sizeof buf, "| `%s` | %u..%u | %s%u | %s | %s | %s | %s | %s%s%s |\n", s.name, s.startBit,
                    s.startBit + s.bits - 1U, s.isSigned ? "int" : "uint", s.bits, s.factor,
                    s.unit[0] != '\0' ? s.unit : "-", range.c_str(),
                    s.overflow == Overflow::Wrap ? "wraps" : "saturates", s.comment,
                    s.values != nullptr ? "; values: " : "", s.values != nullptr ? s.values : "");
      o += buf;
    }
    o += "\n";
  }
  return o;
}

}  // namespace rwtacho::can
