#include "rwtacho/io/logic_trace.hpp"

#include "rwtacho/io/numbers.hpp"

namespace rwtacho::io {

std::string selectChannel(const std::vector<std::string>& channels, const std::string& wanted, std::size_t& index) {
  if (wanted.empty() && channels.size() == 1) {
    index = 0;
    return "";
  }
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (channels[i] == wanted) {
      index = i;
      return "";
    }
  }
  std::string list;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    list += (i == 0 ? "" : ", ") + std::to_string(i) + ":" + channels[i];
  }
  if (channels.empty()) {
    return "the capture has no logic channels";
  }
  if (wanted.empty()) {
    return "the capture has " + std::to_string(channels.size()) + " channels (" + list + "): choose one with --channel";
  }
  std::int64_t k = -1;
  if (parseInteger(wanted, k)) {
    if (k >= 0 && static_cast<std::size_t>(k) < channels.size()) {
      index = static_cast<std::size_t>(k);
      return "";
    }
    return "channel index " + wanted + " is out of range; the capture's channels are " + list;
  }
  return "no channel '" + wanted + "' in the capture; its channels are " + list;
}

}  // namespace rwtacho::io
