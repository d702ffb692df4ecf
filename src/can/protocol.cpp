// Look-ups in the protocol table (can/protocol.hpp).
#include "rwtacho/can/protocol.hpp"

namespace rwtacho::can {

const MessageDef* findMessage(std::uint32_t id) {
  for (std::uint32_t i = 0U; i < kMessageCount; ++i) {
    if (frameId(kMessages[i].msg, kMessages[i].node) == id) {
      return &kMessages[i];
    }
  }
  return nullptr;
}

const MessageDef& messageDef(Msg m, std::uint8_t node) {
  const MessageDef* d = findMessage(frameId(m, node));
  return d != nullptr ? *d : kMessages[0];  // callers pass table constants; the test checks each
}

}  // namespace rwtacho::can
