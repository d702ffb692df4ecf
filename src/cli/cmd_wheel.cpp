// rwtacho wheel: the simulated wheel on a real CAN bus. It plays the simulator's edges (every
// library effect, theta_e misplacement) in real time into a counter, as a wheel's tacho counter
// board would, and sends that counter (WHEEL_COUNTER: cumulative edges and the time of the last
// one, every --counter-period-us) and a heartbeat. Command frames set its speed
// (CMD_WHEEL_SPEED) and inject faults (CMD_WHEEL_EFFECT: missed and spurious pulses, a dead pulse,
// a stuck counter, silence, a restart); each is answered by WHEEL_CMD_ACK.
#include <cmath>
#include <cstdio>
#include <memory>
#include <poll.h>
#include <unistd.h>
#include <vector>

#include "args.hpp"
#include "can_node.hpp"
#include "commands.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/effects/registry.hpp"
#include "rwtacho/sim/simulator.hpp"

namespace rwtacho::cli {
namespace {

enum Effect : std::uint8_t { kNone = 0, kMissed, kSpurious, kDeadPulse, kStuck, kThetaE, kSilent, kRestart };

struct Injection {
  std::uint8_t effect = kNone;
  std::uint32_t param = 0;
  std::uint64_t untilUs = 0;  // 0: until cleared
  std::uint64_t edgesSeen = 0;
};

/// The simulated wheel: a planned run replayed from `originUs` (monotonic) at angle `phaseDeg`.
struct Wheel {
  SimOptions o;
  sim::SimRequest req;
  sim::RunPlan plan;
  std::unique_ptr<sim::EdgeStream> stream;
  std::uint64_t originUs = 0;
  std::string replan(std::uint64_t nowUs, double rpm, double phaseDeg, double horizonSec) {
    o.rpm = rpm;
    o.phaseDeg = phaseDeg;
    o.samples = static_cast<std::size_t>(std::ceil(horizonSec / o.tsSec)) + 2U;
    stream.reset();
    std::string err = buildSimRequest(o, req);
    if (err.empty()) {
      err = sim::plan(req, plan);
    }
    if (!err.empty()) {
      return err;
    }
    stream = std::make_unique<sim::EdgeStream>(req, plan);
    originUs = nowUs;
    return "";
  }
  double angleDeg(std::uint64_t nowUs) const {
    return o.phaseDeg + o.rpm * 6.0 * static_cast<double>(nowUs - originUs) * 1e-6;
  }
};

}  // namespace

int cmdWheel(int argc, char** argv) {
  SimOptions o;
  std::optional<std::string> iface;
  std::optional<std::int64_t> pulses, seed, periodUs;
  std::optional<double> rpm, thetaE, duration, phase;
  bool edgeEvents = false;
  ArgParser ap("wheel", "--rpm RPM [--can IFACE] [--pulses-per-rev P] [--theta-e DEG] [--effect ...]...",
               "The simulated reaction wheel on a CAN bus: its tacho edges, played in real time, are\n"
               "counted and sent as WHEEL_COUNTER frames (docs/can-protocol.md). Command frames set the\n"
               "speed and inject faults. Runs until SIGINT/SIGTERM or --duration.\n"
               "Exit status: 0 done, 1 the bus failed, 2 a bad option.");
  ap.text("--can", "IFACE", "CAN interface (default vcan0)", iface);
  ap.integer("--pulses-per-rev", "P", "tacho pulses per revolution (default 18)", pulses);
  ap.real("--rpm", "RPM", "wheel speed, rpm (>= 0)", rpm);
  ap.real("--phase", "DEG", "wheel angle at start, degrees (default 0)", phase);
  ap.real("--theta-e", "DEG", "nonuniformity: pulses misplaced within +-DEG (seeded by --seed)", thetaE);
  ap.integer("--seed", "N", "seed of every random draw (default 1)", seed);
  ap.repeated("--effect", "NAME[:key=value,...]", "a physical effect of the library (rwtacho simulate --help)",
              o.effects);
  ap.integer("--counter-period-us", "US", "WHEEL_COUNTER period, microseconds (default 1000: 1 kHz)", periodUs);
  ap.flag("--edge-events", "also send every counted edge's time as WHEEL_EDGES frames", edgeEvents);
  ap.real("--duration", "S", "stop after S seconds (default: at SIGINT/SIGTERM, at most 1 day)", duration);
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("wheel", ap.message());
    case ArgParser::Result::Ok: break;
  }
  if (!rpm || *rpm < 0.0 || *rpm > 32767.0) {
    return usageError("wheel", "--rpm is required, 0..32767");
  }
  o.pulsesPerRev = pulses.value_or(18);
  if (o.pulsesPerRev < 1 || o.pulsesPerRev > 1024) {
    return usageError("wheel", "--pulses-per-rev must be 1..1024");
  }
  const std::uint32_t period = static_cast<std::uint32_t>(periodUs.value_or(1000));
  if (periodUs && (*periodUs < 100 || *periodUs > 1000000)) {
    return usageError("wheel", "--counter-period-us must be 100..1000000");
  }
  const double horizon = duration.value_or(86400.0);
  if (!(horizon > 0.0)) {
    return usageError("wheel", "--duration must be > 0 seconds");
  }
  o.tsSec = 0.1;  // the plan's internal grid only; the flight node samples on its own clock
  o.seed = static_cast<std::uint64_t>(seed.value_or(1));
  o.thetaE = thetaE;
  Wheel w;
  w.o = o;
  std::uint64_t startUs = can_node::monotonicUs();
  std::string err = w.replan(startUs, *rpm, phase.value_or(0.0), horizon);
  if (!err.empty()) {
    return usageError("wheel", err);
  }
  platform::linux_can::SocketCanPort port;
  if (!can_node::openBus("wheel", port, iface.value_or("vcan0"))) {
    return 1;
  }
  const hal::CanFilter cmds[] = {{can::frameId(can::Msg::CmdWheelSpeed, can::kWheelNode), 0x7FFU, false},
                                 {can::frameId(can::Msg::CmdWheelEffect, can::kWheelNode), 0x7FFU, false}};
  (void)port.setFilters(cmds, 2U);
  const int tfd = can_node::periodicTimer(period);
  if (tfd < 0) {
    std::fprintf(stderr, "rwtacho wheel: error: timerfd failed\n");
    return 1;
  }
  can_node::installStopHandlers();

  const can::MessageDef& counterDef = can::messageDef(can::Msg::WheelCounter, can::kWheelNode);
  const can::MessageDef& hbDef = can::messageDef(can::Msg::WheelHeartbeat, can::kWheelNode);
  const can::MessageDef& edgesDef = can::messageDef(can::Msg::WheelEdges, can::kWheelNode);
  // edge events since the last wake-up: the edge's number (the cumulative count) and time
  struct EdgeEvent {
    std::uint32_t number;
    std::uint32_t timeUs;
  };
  std::vector<EdgeEvent> pendingEdges;
  std::uint8_t edgesSeq = 0;
  std::uint64_t edgeFrames = 0;
  const can::MessageDef& ackDef = can::messageDef(can::Msg::CmdAck, can::kWheelNode);
  std::uint32_t edgeCount = 0, lastEdgeUs = 0;
  std::uint8_t seq = 0, hbSeq = 0, ackSeq = 0;
  std::uint64_t bootUs = startUs, nextHbUs = startUs, edgesPlayed = 0, sent = 0;
  // Timer periods, and those that passed while the process was not running. The periodic timer
  // keeps the periods on their absolute grid (no drift from a sleep per frame); a late wake-up
  // sends one frame with the total at that instant, as a board whose frame slot passed would.
  // Frames for the periods slept through are not sent late: their totals would be older than
  // their receive time, and the flight node times its sample boundaries by the receive time.
  std::uint64_t expirations = 0, expirationsLate = 0;
  Injection inj;
  const std::uint64_t endUs = startUs + static_cast<std::uint64_t>(horizon * 1e6);
  auto ack = [&](std::uint8_t cmd, std::uint8_t cmdSeq, std::uint8_t result) {
    hal::CanFrame a = can::makeFrame(ackDef, ackSeq++);
    can::putUnsigned(a, can::cmd_ack::kCommand, cmd);
    can::putUnsigned(a, can::cmd_ack::kResult, result);
    can::putUnsigned(a, can::cmd_ack::kCmdSeq, cmdSeq);
    (void)port.send(a, 1000U);
  };
  while (!can_node::stopRequested()) {
    pollfd p[2] = {{tfd, POLLIN, 0}, {port.eventDescriptor(), POLLIN, 0}};
    if (::poll(p, 2, 200) < 0) {
      continue;
    }
    hal::CanFrame in{};
    // commands only when the socket has some: a receive that finds nothing is a system call per
    // timer period for nothing (a quarter of the wheel's calls at 1 kHz)
    while ((p[1].revents & (POLLIN | POLLERR)) != 0 && port.receive(in, 0U) == hal::HalStatus::Ok) {
      const can::MessageDef* def = nullptr;
      if (can::checkFrame(in, def) != can::FrameCheck::Ok) {
        continue;
      }
      const std::uint64_t now = can_node::monotonicUs();
      if (def->msg == can::Msg::CmdWheelSpeed) {
        const double target = static_cast<double>(can::getSigned(in, can::cmd_wheel_speed::kRpm)) / 65536.0;
        const auto ramp = can::getUnsigned(in, can::cmd_wheel_speed::kRamp);
        if (ramp != 0U || target < 0.0 || !o.effects.empty()) {
          ack(static_cast<std::uint8_t>(def->msg), in.data[0], can::cmd_ack::kNotAllowed);  // steps only, const speed
          continue;
        }
        const double angle = std::fmod(w.angleDeg(now), 360.0);
        // edges up to now are already counted; the new run starts at this angle
        err = w.replan(now, target, angle, static_cast<double>(endUs - now) * 1e-6 + 1.0);
        ack(static_cast<std::uint8_t>(def->msg), in.data[0],
            err.empty() ? can::cmd_ack::kAccepted : can::cmd_ack::kMalformed);
      } else if (def->msg == can::Msg::CmdWheelEffect) {
        const auto e = static_cast<std::uint8_t>(can::getUnsigned(in, can::cmd_wheel_effect::kEffect));
        const auto param = static_cast<std::uint32_t>(can::getUnsigned(in, can::cmd_wheel_effect::kParam));
        const auto durMs = can::getUnsigned(in, can::cmd_wheel_effect::kDurationMs);
        if (e > kRestart || ((e == kMissed || e == kSpurious) && param == 0U) ||
            (e == kDeadPulse && param >= static_cast<std::uint32_t>(o.pulsesPerRev))) {
          ack(static_cast<std::uint8_t>(def->msg), in.data[0], can::cmd_ack::kMalformed);
          continue;
        }
        if (e == kRestart) {
          edgeCount = 0U;  // the counter board reboots: counter, uptime and sequence from zero
          seq = 0U;
          hbSeq = 0U;
          bootUs = now;
        } else if (e == kThetaE) {
          w.o.thetaE = static_cast<double>(param) * 1e-3;
          err =
              w.replan(now, w.o.rpm, std::fmod(w.angleDeg(now), 360.0), static_cast<double>(endUs - now) * 1e-6 + 1.0);
        } else {
          inj = Injection{e, param, durMs == 0U ? 0U : now + durMs * 1000U, 0U};
        }
        ack(static_cast<std::uint8_t>(def->msg), in.data[0], can::cmd_ack::kAccepted);
      }
    }
    if ((p[0].revents & POLLIN) == 0) {
      continue;
    }
    const std::uint64_t fired = can_node::readTimer(tfd);
    if (fired == 0U) {
      continue;
    }
    expirations += fired;
    expirationsLate += fired - 1U;
    const std::uint64_t now = can_node::monotonicUs();
    if (now >= endUs) {
      break;
    }
    if (inj.untilUs != 0U && now >= inj.untilUs) {
      inj = Injection{};
    }
    const double tSec = static_cast<double>(now - w.originUs) * 1e-6;
    w.stream->emitUntil(tSec, [&](const effects::Edge& e) {
      if (e.tSec <= 0.0) {
        return;  // the plan's warm-up before its start
      }
      ++edgesPlayed;
      ++inj.edgesSeen;
      if (inj.effect == kStuck || (inj.effect == kDeadPulse && e.pulse == static_cast<std::int32_t>(inj.param)) ||
          (inj.effect == kMissed && inj.edgesSeen % inj.param == 0U)) {
        return;  // not counted
      }
      const std::uint32_t added = (inj.effect == kSpurious && inj.edgesSeen % inj.param == 0U) ? 2U : 1U;
      lastEdgeUs = static_cast<std::uint32_t>(static_cast<std::uint64_t>(e.tSec * 1e6) + (w.originUs - bootUs));
      for (std::uint32_t k = 0; k < added && edgeEvents; ++k) {
        pendingEdges.push_back({edgeCount + 1U + k, lastEdgeUs});
      }
      edgeCount += added;
    });
    if (inj.effect == kSilent) {
      pendingEdges.clear();
      continue;  // a silent wheel sends nothing
    }
    // the edge events first, two a frame where the second follows within the 16-bit delta: a
    // receiver that has the counter frame's total then has the times of every edge it counts
    for (std::size_t k = 0; k < pendingEdges.size();) {
      hal::CanFrame ev = can::makeFrame(edgesDef, edgesSeq++);
      can::putUnsigned(ev, can::wheel_edges::kFirstEdge, pendingEdges[k].number);
      can::putUnsigned(ev, can::wheel_edges::kEdgeTime, pendingEdges[k].timeUs);
      const bool pair = k + 1U < pendingEdges.size() &&
                        pendingEdges[k + 1U].timeUs - pendingEdges[k].timeUs < 0xFFFFU;  // wheel us, no wrap here
      if (pair) {
        can::putUnsigned(ev, can::wheel_edges::kNextDelta, pendingEdges[k + 1U].timeUs - pendingEdges[k].timeUs + 1U);
      }
      k += pair ? 2U : 1U;
      if (port.send(ev, 0U) == hal::HalStatus::Ok) {
        ++edgeFrames;
      }
    }
    hal::CanFrame c = can::makeFrame(counterDef, seq++);
    can::putUnsigned(c, can::wheel_counter::kEdgeCount, edgeCount);
    can::putUnsigned(c, can::wheel_counter::kLastEdgeUs, lastEdgeUs);
    if (port.send(c, 0U) == hal::HalStatus::Ok) {
      ++sent;
    }
    pendingEdges.clear();
    if (now >= nextHbUs) {
      nextHbUs += 1000000U;
      hal::CanFrame h = can::makeFrame(hbDef, hbSeq++);
      can::putUnsigned(h, can::wheel_heartbeat::kState, 1U);
      can::putSigned(h, can::wheel_heartbeat::kSpeedCmd, static_cast<std::int64_t>(std::lround(w.o.rpm)));
      can::putUnsigned(h, can::wheel_heartbeat::kUptimeMs, (now - bootUs) / 1000U);
      (void)port.send(h, 0U);
    }
  }
  ::close(tfd);
  const auto& st = port.stats();
  std::fprintf(stderr,
               "rwtacho wheel: %llu edges played, %u counted, %llu counter frames sent, %u not sent (queue full), "
               "%u send errors; %llu timer periods, %llu of them passed while the wheel was not running; %llu edge "
               "event frames; %llu us of CPU\n",
               static_cast<unsigned long long>(edgesPlayed), edgeCount, static_cast<unsigned long long>(sent),
               st.txDropped, st.txErrors, static_cast<unsigned long long>(expirations),
               static_cast<unsigned long long>(expirationsLate), static_cast<unsigned long long>(edgeFrames),
               static_cast<unsigned long long>(can_node::cpuTimeUs()));
  return 0;
}

}  // namespace rwtacho::cli
