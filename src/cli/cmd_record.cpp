// rwtacho record: writes the bus in the candump -L format (can/candump_log.hpp), the one
// canplayer, python-can and Wireshark read, with the kernel's receive timestamps (CLOCK_REALTIME).
// Every line goes to the file in one write() as it is received: stopping the recorder (SIGINT,
// SIGTERM, --duration) or killing it (SIGKILL) loses nothing already recorded and leaves whole
// lines only. A write that fails part-way (full disk, file size limit) is cut back to the last
// complete line and ends the run with an error. Frames the kernel dropped at the recorder's
// socket (SO_RXQ_OVFL) are reported at the end, never hidden.
// rwtacho record --decode LOG --out CSV: the log decoded into the count-log contract.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

#include "args.hpp"
#include "can_node.hpp"
#include "commands.hpp"
#include "rwtacho/can/candump_count_log.hpp"
#include "rwtacho/can/candump_log.hpp"
#include "rwtacho/can/wheel_count_log.hpp"

namespace rwtacho::cli {

int cmdRecord(int argc, char** argv) {
  std::optional<std::string> iface, out, decode;
  std::optional<double> duration, wheelTs;
  std::optional<std::int64_t> pulses;
  bool wheel = false;
  ArgParser ap("record",
               "--out LOG [--can IFACE] [--duration S] | --decode LOG --out CSV [--boundaries MODE | --wheel --ts S "
               "[--pulses-per-rev P]]",
               "Records every frame on IFACE in the candump -L format:\n"
               "  (1700000000.123456) vcan0 123#DEADBEEF\n"
               "(kernel receive time, CLOCK_REALTIME). With --decode, decodes such a log (the flight\n"
               "node's telemetry) into the count-log CSV that rwtacho analyze reads; with --wheel, the\n"
               "wheel's own counter frames (count and time of the last edge, in the wheel's clock)\n"
               "sampled every --ts seconds of the wheel's clock instead (no flight-node tick timing).\n"
               "Exit status: 0 done, 1 the bus or the file failed, 2 a bad option.");
  ap.text("--can", "IFACE", "CAN interface (default vcan0)", iface);
  ap.text("--out", "FILE", "log to write (record) or count-log CSV (decode)", out);
  ap.real("--duration", "S", "stop after S seconds (default: at SIGINT/SIGTERM)", duration);
  ap.text("--decode", "LOG", "decode a recorded candump -L log instead of recording", decode);
  ap.flag("--wheel", "with --decode: count log from the WHEEL_COUNTER frames, not the telemetry", wheel);
  std::optional<std::string> boundaries;
  ap.text("--boundaries", "MODE",
          "with --decode: auto (default: a version-4 log's counts exact at their ticks on the wheel's clock, the "
          "others left out; older logs as received) or received (every count the node sent, each boundary at the "
          "receive time of the total it latched)",
          boundaries);
  ap.real("--ts", "S", "with --wheel: sampling period of the count log, seconds of the wheel's clock", wheelTs);
  ap.integer("--pulses-per-rev", "P", "with --wheel: P (default: the log's FSW_CONFIG)", pulses);
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("record", ap.message());
    case ArgParser::Result::Ok: break;
  }
  if (!out || out->empty()) {
    return usageError("record", "--out is required");
  }
  if ((wheel || wheelTs || pulses) && !decode) {
    return usageError("record", "--wheel, --ts and --pulses-per-rev go with --decode");
  }
  if (wheel && !(wheelTs && *wheelTs > 0.0)) {
    return usageError("record", "--wheel needs --ts S > 0");
  }
  if (boundaries && (!decode || wheel || (*boundaries != "auto" && *boundaries != "received"))) {
    return usageError("record", "--boundaries auto|received goes with --decode of the telemetry");
  }
  if ((wheelTs || pulses) && !wheel) {
    return usageError("record", "--ts and --pulses-per-rev go with --wheel");
  }
  if (pulses && (*pulses < 1 || *pulses > 1024)) {
    return usageError("record", "--pulses-per-rev must be 1..1024");
  }
  if (decode) {
    io::CountLog log;
    std::string err;
    if (wheel) {
      std::FILE* in = std::fopen(decode->c_str(), "rb");
      if (in == nullptr) {
        std::fprintf(stderr, "rwtacho record: error: cannot read %s: %s\n", decode->c_str(), std::strerror(errno));
        return 1;
      }
      can::WheelLogOptions o;
      o.tsSec = *wheelTs;
      if (pulses) {
        o.pulsesPerRev = static_cast<int>(*pulses);
      }
      io::LineReader lines(in);  // streamed: the decoder holds its samples, not the recording
      err = can::countLogFromWheelFrames(lines, *decode, o, log);
      std::fclose(in);
    } else {
      err = can::readCountLogAnyFormat(
          *decode, log,
          boundaries.value_or("auto") == "received" ? can::BoundaryMode::Received : can::BoundaryMode::Auto);
    }
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho record: error: %s\n", err.c_str());
      return 1;
    }
    const std::string werr = io::writeCountLog(*out, log);
    if (!werr.empty()) {
      std::fprintf(stderr, "rwtacho record: error: %s\n", werr.c_str());
      return 1;
    }
    return 0;
  }
  const std::string name = iface.value_or("vcan0");
  if (!can::isValidInterfaceName(name.c_str())) {
    return usageError("record", "--can: '" + name + "' is not an interface name of letters and digits");
  }
  if (duration && !(*duration > 0.0)) {
    return usageError("record", "--duration must be > 0 seconds");
  }
  platform::linux_can::SocketCanPort port;
  if (!can_node::openBus("record", port, name)) {
    return 1;
  }
  const int fd = ::open(out->c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    std::fprintf(stderr, "rwtacho record: error: cannot write %s: %s\n", out->c_str(), std::strerror(errno));
    return 1;
  }
  can_node::installStopHandlers();
  // a file size limit then fails the write (EFBIG) instead of killing the recorder mid-line
  std::signal(SIGXFSZ, SIG_IGN);
  const std::uint64_t end = duration ? can_node::monotonicUs() + static_cast<std::uint64_t>(*duration * 1e6) : 0U;
  std::uint64_t frames = 0, downs = 0;
  off_t complete = 0;  // bytes of whole lines in the file
  bool ok = true;
  while (!can_node::stopRequested() && (end == 0U || can_node::monotonicUs() < end)) {
    hal::CanFrame fr{};
    const hal::HalStatus s = port.receive(fr, 100000U);
    if (s == hal::HalStatus::Timeout) {
      continue;
    }
    if (s != hal::HalStatus::Ok) {
      ++downs;  // interface down: keep the socket, frames come back when it is up again
      std::fprintf(stderr, "rwtacho record: warning: %s\n", port.errorText());
      continue;
    }
    const std::string line = can::formatCandumpLine(fr, fr.timestampUs, name.c_str()) + "\n";
    std::size_t done = 0;
    while (done < line.size()) {
      const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
      if (n < 0 && errno == EINTR) {
        continue;
      }
      if (n <= 0) {
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    if (done < line.size()) {
      const int e = errno;
      const bool cut = ::ftruncate(fd, complete) == 0;  // no part of a line stays behind
      std::fprintf(stderr, "rwtacho record: error: writing %s failed (%s)%s; the %llu complete lines before are kept\n",
                   out->c_str(), std::strerror(e), cut ? "" : " and the partial line could not be removed",
                   static_cast<unsigned long long>(frames));
      ok = false;
      break;
    }
    complete += static_cast<off_t>(line.size());
    ++frames;
  }
  if (::fsync(fd) != 0 && errno != EINVAL) {
    std::fprintf(stderr, "rwtacho record: error: syncing %s failed: %s\n", out->c_str(), std::strerror(errno));
    ok = false;
  }
  if (::close(fd) != 0) {
    ok = false;
  }
  std::fprintf(stderr, "rwtacho record: %llu frames written to %s; kernel drops at this socket (SO_RXQ_OVFL): %u\n",
               static_cast<unsigned long long>(frames), out->c_str(), port.stats().rxDropped);
  (void)downs;
  return ok ? 0 : 1;
}

}  // namespace rwtacho::cli
