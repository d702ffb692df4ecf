// The DBC text of the protocol table (can/dbc_writer.hpp).
#include "rwtacho/can/dbc_writer.hpp"

#include <cinttypes>
#include <cstdio>
#include <cstdlib>

#include "rwtacho/can/protocol.hpp"

namespace rwtacho::can {
namespace {

const char* senderName(Sender s) {
  switch (s) {
    case Sender::Wheel: return "WHEEL";
    case Sender::Fsw: return "FSW";
    case Sender::Ground: return "GROUND";
  }
  return "Vector__XXX";
}

const char* receiverOf(const MessageDef& m) {
  if (m.sender == Sender::Ground) {
    return m.node == kWheelNode ? "WHEEL" : "FSW";
  }
  return m.sender == Sender::Wheel ? "FSW" : "GROUND";
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace

std::string generateDbc() {
  std::string o;
  o += "VERSION \"rwtacho-can-" + std::to_string(kProtocolVersion) + "\"\n\n\n";
  o += "NS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tBA_DEF_DEF_\n\n";
  o += "BS_:\n\nBU_: WHEEL FSW GROUND\n\n";
  for (const MessageDef& m : kMessages) {
    const std::uint32_t id = frameId(m.msg, m.node);
    o +=
        "\nBO_ " + std::to_string(id) + " " + m.name + ": " + std::to_string(m.dlc) + " " + senderName(m.sender) + "\n";
    for (const SignalDef* sig : m.signals) {
      const SignalDef& s = *sig;
      const double factor = std::strtod(s.factor, nullptr);
      const double rawMin = s.isSigned ? -static_cast<double>(1ULL << (s.bits - 1U)) : 0.0;
      const double rawMax = s.isSigned ? static_cast<double>((1ULL << (s.bits - 1U)) - 1ULL)
                                       : static_cast<double>((1ULL << s.bits) - 1ULL);
      o += " SG_ " + std::string(s.name) + " : " + std::to_string(s.startBit) + "|" + std::to_string(s.bits) + "@1" +
           (s.isSigned ? "-" : "+") + " (" + s.factor + ",0) [" + num(rawMin * factor) + "|" + num(rawMax * factor) +
           "] \"" + s.unit + "\" " + receiverOf(m) + "\n";
    }
  }
  o += "\n\n";
  for (const MessageDef& m : kMessages) {
    const std::uint32_t id = frameId(m.msg, m.node);
    o += "CM_ BO_ " + std::to_string(id) + " \"" + m.comment + "\";\n";
    for (const SignalDef* sig : m.signals) {
      const SignalDef& s = *sig;
      o += "CM_ SG_ " + std::to_string(id) + " " + s.name + " \"" + s.comment +
           (s.overflow == Overflow::Wrap ? " (wraps)" : " (saturates)") + "\";\n";
    }
  }
  o += "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n";
  o += "BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n";
  for (const MessageDef& m : kMessages) {
    if (m.cycleMs != 0U) {
      o += "BA_ \"GenMsgCycleTime\" BO_ " + std::to_string(frameId(m.msg, m.node)) + " " + std::to_string(m.cycleMs) +
           ";\n";
    }
  }
  for (const MessageDef& m : kMessages) {
    for (const SignalDef* sig : m.signals) {
      const SignalDef& s = *sig;
      if (s.values != nullptr) {
        o += "VAL_ " + std::to_string(frameId(m.msg, m.node)) + " " + s.name + " " + s.values + " ;\n";
      }
    }
  }
  return o;
}

}  // namespace rwtacho::can
