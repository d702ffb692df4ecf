#include "rwtacho/io/logic_trace.hpp"

#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "rwtacho/io/message_text.hpp"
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
  // the channels as "0:NAME, 1:NAME, ...", cut to one short line: a real logic analyzer has up to
  // about 32 channels (all 16 of a ChronoVu LA-16 fit), a file may name hundreds with long names,
  // so the list stops with how many there are in all
  constexpr std::size_t kListMax = 320;
  std::string list;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const std::string item = (i == 0 ? "" : ", ") + std::to_string(i) + ":" + forMessage(channels[i]);
    if (i > 0 && list.size() + item.size() > kListMax) {
      list += ", ... " + std::to_string(channels.size()) + " channels in all";
      break;
    }
    list += item;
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
    return "channel index " + forMessage(wanted) + " is out of range; the capture's channels are " + list;
  }
  return "no channel '" + forMessage(wanted) + "' in the capture; its channels are " + list;
}

std::string readCaptureBytes(const std::string& path, std::string& bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return path + ": is a directory, not a capture";
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return path + ": cannot open file";
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    return path + ": read error";
  }
  bytes = ss.str();
  return "";
}

}  // namespace rwtacho::io
