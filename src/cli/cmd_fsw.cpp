// rwtacho fsw: the flight node on a CAN bus. The same flight core as the OBC build
// (core::TickLatch + core::SpeedTask, the hardware-counter path: the tick latches a counter
// register), fed from the wheel's WHEEL_COUNTER frames, and with --estimator a capture estimator
// through the capture path (core::EdgeRing + core::CapturePath: the WHEEL_EDGES edge events with
// their wheel-clock times, the wheel's clock as the capture timer); a periodic sampling task on a POSIX
// timer (timerfd, CLOCK_MONOTONIC; SCHED_FIFO with --realtime when permitted); the monitor;
// telemetry out (nine TEL_* frames per sample, events, heartbeat, the configuration).
//
// Everything the bus does wrong is counted and flagged, never a crash: wrong DLC, unknown ids,
// remote or extended frames (bad_frames), lost, duplicated or reordered wheel frames (by their
// sequence numbers), a wheel that goes quiet or restarts, socket drops (SO_RXQ_OVFL), a full
// transmit queue, the interface going down and up.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <poll.h>
#include <sched.h>
#include <unistd.h>

#include "args.hpp"
#include "can_node.hpp"
#include "commands.hpp"
#include "rwtacho/can/edge_events.hpp"
#include "rwtacho/can/edge_neighbours.hpp"
#include "rwtacho/can/sequence.hpp"
#include "rwtacho/can/signal_codec.hpp"
#include "rwtacho/can/telemetry_frames.hpp"
#include "rwtacho/can/tick_timing.hpp"
#include "rwtacho/can/wheel_clock.hpp"
#include "rwtacho/core/capture_path.hpp"
#include "rwtacho/core/edge_ring.hpp"
#include "rwtacho/core/pulse_counter.hpp"
#include "rwtacho/core/speed_task.hpp"
#include "rwtacho/io/atomic_file.hpp"

namespace rwtacho::cli {
namespace {

/// The wheel's clock as the capture timer: WHEEL_EDGES and WHEEL_COUNTER times are microseconds
/// modulo 2^24.
constexpr core::CaptureTimer kWheelClock{1'000'000U, 24U};

struct FswNode {
  platform::linux_can::SocketCanPort port;
  core::TickLatch<> latch;
  core::SpeedTask<> task;
  // the capture path (--estimator calibrated|t_method|mt_method): the edges of the wheel's
  // WHEEL_EDGES frames in the ring, the latched total's wheel-clock time as the tick's timer value
  core::EdgeRing<> ring;
  core::CapturePath capture{ring, kWheelClock};
  core::TickLatch<> timerLatch;
  bool useCapture = false;
  std::uint64_t edgesQueued = 0U, edgeFrames = 0U;
  core::TachoConfig cfg{};
  std::uint32_t counterPeriodUs = 1000U;
  // the counter register rebuilt from the wheel's frames
  std::uint32_t reg = 0U;
  std::uint32_t lastWheelCount = 0U;
  bool wheelPrimed = false;
  std::uint32_t lastUptimeMs = 0U;
  bool uptimePrimed = false;
  can::SequenceTracker wheelSeq;
  std::uint64_t lastWheelFrameUs = 0U;
  // the instant the register's total refers to: the receive time of the frame that carried it,
  // and that frame's wheel-clock time of its last edge (TEL_TIMING)
  std::uint64_t totalFrameUs = 0U;
  std::uint32_t totalEdgeUs = 0U;
  std::uint32_t wheelFramesThisSample = 0U;
  // TEL_EDGES: the wheel-clock times of recent edges by number, the wheel's clock against the
  // node's, and the previous tick's instant on it with the total that tick latched
  can::KnownEdges knownEdges;
  can::WheelClock wheelClock;
  struct PastTick {
    bool valid;
    std::uint32_t instantUs, total, edgeUs;  ///< the instant the node took, the total it latched
  };
  std::array<PastTick, can::tel_edges::kMaxAge + 1U> pastTicks{};
  std::uint32_t edgesAge = 1U;  ///< sets between a tick and its TEL_EDGES (about 80 ms)
  static std::uint32_t edgesAgeFor(std::uint32_t periodUs) {
    const std::uint32_t a = (80000U + periodUs - 1U) / periodUs;
    return a < 1U ? 1U : a > can::tel_edges::kMaxAge ? can::tel_edges::kMaxAge : a;
  }
  bool wheelSilent = false;
  std::uint64_t silentAfterUs = 50000U;
  // node counters and flags since the last sample
  can::NodeCounters counters{};
  std::uint16_t pendingFlags = 0U;
  std::uint32_t lastRxDropped = 0U;
  std::uint32_t lastDownEvents = 0U;
  bool realtime = false;
  bool latched = false;
  std::uint32_t maxTickLateUs = 0U;
  std::uint64_t wheelRestarts = 0U, eventsSent = 0U, setsSent = 0U, commands = 0U;
  std::uint8_t telSeq = 0U, evSeq = 0U, hbSeq = 0U, cfgSeq = 0U, ackSeq = 0U;
  std::uint64_t startUs = 0U;

  void send(const hal::CanFrame& f) { (void)port.send(f, 200U); }

  void event(std::uint8_t code, std::uint32_t sample, std::uint32_t detail) {
    hal::CanFrame f = can::makeFrame(can::messageDef(can::Msg::FswEvent, can::kFswNode), evSeq++);
    can::putUnsigned(f, can::fsw_event::kCode, code);
    can::putUnsigned(f, can::fsw_event::kSampleIndex, sample);
    can::putUnsigned(f, can::fsw_event::kDetail, detail);
    send(f);
    ++eventsSent;
  }

  void sendConfig() {
    hal::CanFrame f = can::makeFrame(can::messageDef(can::Msg::FswConfig, can::kFswNode), cfgSeq++);
    can::putUnsigned(f, can::config_fields::kPulsesPerRev, cfg.pulsesPerRev);
    can::putUnsigned(f, can::config_fields::kSamplePeriodUs, cfg.samplePeriodUs);
    can::putUnsigned(f, can::config_fields::kWindow, cfg.windowSamples);
    can::putUnsigned(f, can::config_fields::kThetaE,
                     cfg.tachoModel == core::TachoModel::Ideal ? 0U : (cfg.thetaEMilliDeg + 50U) / 100U);
    send(f);
  }

  void sendHeartbeat() {
    hal::CanFrame f = can::makeFrame(can::messageDef(can::Msg::FswHeartbeat, can::kFswNode), hbSeq++);
    const std::uint32_t st = task.telemetry().status;
    const std::uint8_t state = (st & core::status::kNotConfigured) != 0U ? 0U : wheelSilent ? 3U : latched ? 2U : 1U;
    can::putUnsigned(f, can::fsw_heartbeat::kState, state);
    can::putUnsigned(f, can::fsw_heartbeat::kTickTimingUs, tickTimingUs());
    can::putUnsigned(f, can::fsw_heartbeat::kMaxTickLateUs, maxTickLateUs);
    can::putUnsigned(f, can::fsw_heartbeat::kUptimeS, (can_node::monotonicUs() - startUs) / 1000000U);
    send(f);
  }

  /// The tick-timing bound of this node (--tick-timing-us): how far the instant of the latched
  /// counter may be from the tick's nominal instant. The latched total is the one of the last wheel
  /// frame, so the boundary is off by |nominal instant - that frame's kernel receive time| plus up
  /// to one counter period (the wheel reads its counter before the frame reaches the bus). A timer
  /// that wakes late moves the boundary only if new frames arrived after the nominal instant (on
  /// a stalled machine the wheel stalls too); the lateness itself is reported apart
  /// (max_tick_late). Measured at every tick.
  std::uint32_t tickTimingBoundUs = 3000U;
  std::uint32_t tickTimingUs() const { return tickTimingBoundUs; }
  std::uint32_t timingExceeded = 0U;
  std::uint64_t maxTimingUs = 0U;    ///< largest tick timing seen (counter age + lateness)
  can::TickTimingStats timingStats;  ///< every tick's timing: the percentiles in --summary

  void ack(std::uint8_t cmd, std::uint8_t cmdSeq, std::uint8_t result) {
    hal::CanFrame a = can::makeFrame(can::messageDef(can::Msg::CmdAck, can::kFswNode), ackSeq++);
    can::putUnsigned(a, can::cmd_ack::kCommand, cmd);
    can::putUnsigned(a, can::cmd_ack::kResult, result);
    can::putUnsigned(a, can::cmd_ack::kCmdSeq, cmdSeq);
    send(a);
  }

  void onWheelCounter(const hal::CanFrame& f, std::uint64_t nowUs) {
    const can::SeqVerdict v = wheelSeq.accept(f.data[0]);
    lastWheelFrameUs = nowUs;
    if (v == can::SeqVerdict::Duplicate || v == can::SeqVerdict::Reordered) {
      counters.wheelFramesDisordered = wheelSeq.duplicates() + wheelSeq.reordered();
      return;  // an old total: nothing new (the cumulative counter makes it harmless)
    }
    if (v == can::SeqVerdict::Gap) {
      pendingFlags |= can::node_flag::kWheelSeqGap;  // nothing lost: the next total carries it
    }
    counters.wheelFramesLost = wheelSeq.lost();
    const auto count = static_cast<std::uint32_t>(can::getUnsigned(f, can::wheel_counter::kEdgeCount));
    // the register holds this frame's total from now on (a restart keeps it: counting resumes
    // from the new total), so its instant is this frame's
    totalFrameUs = nowUs;
    totalEdgeUs = static_cast<std::uint32_t>(can::getUnsigned(f, can::wheel_counter::kLastEdgeUs));
    ++wheelFramesThisSample;
    if (!wheelPrimed) {
      wheelPrimed = true;
      lastWheelCount = count;
      knownEdges.record(count, totalEdgeUs);
      return;
    }
    const std::uint32_t delta = count - lastWheelCount;  // wrapping difference
    lastWheelCount = count;
    if (delta >= 0x80000000U) {
      onWheelRestart(nowUs);  // the counter went backwards: the wheel electronics restarted
      knownEdges.record(count, totalEdgeUs);
      return;
    }
    if (delta != 0U) {
      knownEdges.record(count, totalEdgeUs);  // the time of the edge numbered by this total
      wheelClock.observe(totalEdgeUs, nowUs);
    }
    reg += delta;
  }

  void onWheelEdges(const hal::CanFrame& f, std::uint64_t nowUs) {
    ++edgeFrames;
    if (wheelPrimed) {
      knownEdges.recordEvents(f, lastWheelCount);
      wheelClock.observe(static_cast<std::uint32_t>(can::getUnsigned(f, can::wheel_edges::kEdgeTime)), nowUs);
    }
    if (!useCapture || !wheelPrimed) {
      return;  // numbered against the register only once a counter frame said its total
    }
    can::EdgeEvent e[2];
    const std::uint32_t n = can::edgesToCount(f, reg, lastWheelCount, e);
    for (std::uint32_t k = 0U; k < n; ++k) {
      ring.ISR_push(e[k].seq, e[k].timeUs);  // the capture "ISR": the edge and its time
      ++edgesQueued;
    }
  }

  void onWheelRestart(std::uint64_t) {
    ++wheelRestarts;
    knownEdges.clear();  // its edge numbers and its clock start again
    wheelClock.reset();
    pastTicks = {};
    pendingFlags |= can::node_flag::kWheelRestarted;
    event(6U, task.telemetry().sampleIndex, static_cast<std::uint32_t>(wheelRestarts));
    wheelSeq.reset();
  }

  void onWheelHeartbeat(const hal::CanFrame& f, std::uint64_t nowUs) {
    const auto up = static_cast<std::uint32_t>(can::getUnsigned(f, can::wheel_heartbeat::kUptimeMs));
    if (uptimePrimed && up < lastUptimeMs) {
      // a restart the counter frames did not show yet (its counter had not passed the old one)
      if ((pendingFlags & can::node_flag::kWheelRestarted) == 0U) {
        onWheelRestart(nowUs);
      }
    }
    uptimePrimed = true;
    lastUptimeMs = up;
  }

  void onCommand(const can::MessageDef& def, const hal::CanFrame& f) {
    ++commands;
    const std::uint8_t code = static_cast<std::uint8_t>(def.msg);
    if (def.msg == can::Msg::CmdFswClearFault) {
      if (can::getUnsigned(f, can::cmd_fsw_clear::kKey) != can::cmd_fsw_clear::kClearKey) {
        ack(code, f.data[0], can::cmd_ack::kMalformed);
        return;
      }
      task.clearFault();  // the core's own command: counters and the held reference are kept
      ack(code, f.data[0], can::cmd_ack::kAccepted);
      return;
    }
    core::TachoConfig c = cfg;
    c.pulsesPerRev = static_cast<std::uint32_t>(can::getUnsigned(f, can::config_fields::kPulsesPerRev));
    c.samplePeriodUs = static_cast<std::uint32_t>(can::getUnsigned(f, can::config_fields::kSamplePeriodUs));
    c.windowSamples = static_cast<std::uint16_t>(can::getUnsigned(f, can::config_fields::kWindow));
    const auto theta = static_cast<std::uint32_t>(can::getUnsigned(f, can::config_fields::kThetaE));
    c.tachoModel = theta == 0U ? core::TachoModel::Ideal : core::TachoModel::Nonuniform;
    c.thetaEMilliDeg = theta * 100U;
    const core::ConfigError e = core::validate(c);
    if (e != core::ConfigError::Ok) {
      const auto reason = static_cast<std::uint8_t>(can::cmd_ack::kConfigRefusedBase + static_cast<std::uint8_t>(e));
      ack(code, f.data[0], reason);
      event(9U, task.telemetry().sampleIndex, reason);
      return;
    }
    cfg = c;
    (void)task.configure(cfg);
    edgesAge = edgesAgeFor(cfg.samplePeriodUs);
    pastTicks = {};
    rearm = true;
    ack(code, f.data[0], can::cmd_ack::kAccepted);
    event(10U, task.telemetry().sampleIndex, 0U);
    sendConfig();
  }
  bool rearm = false;
  std::uint32_t receiveErrors = 0U;
  std::uint64_t rtOffsetUs = 0U;  ///< CLOCK_REALTIME - CLOCK_MONOTONIC (can_node::realtimeOffsetUs)
  bool rtOffsetKnown = false;

  void drainBus() {
    std::uint64_t mono = 0U;
    for (int i = 0; i < 4096; ++i) {  // bounded: a flood cannot starve the sampling tick
      hal::CanFrame f{};
      const hal::HalStatus s = port.receive(f, 0U);
      if (s == hal::HalStatus::Timeout) {
        break;
      }
      if (s != hal::HalStatus::Ok) {
        if (++receiveErrors <= 5U) {
          std::fprintf(stderr, "rwtacho fsw: warning: %s\n", port.errorText());
        }
        if (port.stats().downEvents != lastDownEvents) {
          lastDownEvents = port.stats().downEvents;
          pendingFlags |= can::node_flag::kInterfaceDown;
          event(7U, task.telemetry().sampleIndex, 1U);
        }
        break;
      }
      // the frame's kernel receive time (SO_TIMESTAMPNS, CLOCK_REALTIME) on the monotonic clock,
      // through the clocks' difference read with nothing between the reads (refreshed per drain)
      // "now" once per drain, again only for a frame received after it (the sanity check below)
      if (i == 0) {
        mono = can_node::monotonicUs();
      } else if (rtOffsetKnown && f.timestampUs > rtOffsetUs && f.timestampUs - rtOffsetUs > mono) {
        mono = can_node::monotonicUs();
      }
      if (i == 0 || !rtOffsetKnown) {
        std::uint64_t o = 0U;
        bool got = false;
        for (int k = 0; k < 4 && !got; ++k) {
          got = can_node::realtimeOffsetUs(o);
        }
        if (got) {
          rtOffsetUs = o;
          rtOffsetKnown = true;
        }
      }
      const std::uint64_t offsetUs = rtOffsetUs;
      const std::uint64_t now = rtOffsetKnown && f.timestampUs > offsetUs && f.timestampUs - offsetUs <= mono
                                    ? f.timestampUs - offsetUs
                                    : mono;
      const can::MessageDef* def = nullptr;
      const can::FrameCheck c = can::checkFrame(f, def);
      if (c == can::FrameCheck::ErrorFrame) {
        const hal::CanBusState st = port.busState();
        pendingFlags |= st == hal::CanBusState::BusOff    ? can::node_flag::kBusOff
                        : st == hal::CanBusState::Passive ? can::node_flag::kBusErrorPassive
                                                          : 0U;
        event(7U, task.telemetry().sampleIndex, static_cast<std::uint32_t>(f.id & 0xFFFFU));
        continue;
      }
      if (c != can::FrameCheck::Ok) {
        ++counters.badFrames;
        pendingFlags |= can::node_flag::kBadFrame;
        continue;
      }
      switch (def->msg) {
        case can::Msg::WheelCounter: onWheelCounter(f, now); break;
        case can::Msg::WheelHeartbeat: onWheelHeartbeat(f, now); break;
        case can::Msg::WheelEdges: onWheelEdges(f, now); break;
        case can::Msg::CmdFswClearFault:
        case can::Msg::CmdFswConfigure: onCommand(*def, f); break;
        default: break;  // other nodes' traffic (another flight node's telemetry, acks)
      }
    }
    if (port.stats().rxDropped != lastRxDropped) {
      const std::uint32_t more = port.stats().rxDropped - lastRxDropped;
      lastRxDropped = port.stats().rxDropped;
      counters.rxDropped = lastRxDropped;
      pendingFlags |= can::node_flag::kRxOverflow;
      event(8U, task.telemetry().sampleIndex, more);
    }
  }

  void onTick(std::uint64_t expirations, std::uint64_t nowUs, std::uint64_t expectedUs) {
    const std::uint64_t late = nowUs > expectedUs ? nowUs - expectedUs : 0U;
    maxTickLateUs = late > 0xFFFFU ? 0xFFFFU : static_cast<std::uint32_t>(late > maxTickLateUs ? late : maxTickLateUs);
    // the latched counter's instant is that of the frame that carried its total; the tick's
    // nominal one `expectedUs`
    const std::uint64_t timing = can::boundaryTimingUs(expectedUs, totalFrameUs, counterPeriodUs);
    if (wheelPrimed) {
      maxTimingUs = timing > maxTimingUs ? timing : maxTimingUs;
      timingStats.record(timing);
    }
    if (wheelPrimed && timing > tickTimingBoundUs) {
      ++timingExceeded;
      pendingFlags |= can::node_flag::kTickTimingExceeded;
    }
    // The tick "ISR": one latch per expiration, so missed ticks show as a gap in the sequence.
    // With a capture estimator the timer latch takes the wheel-clock time of the latched total's
    // last edge: the edges numbered up to the register's value are exactly those at or before it.
    for (std::uint64_t i = 0U; i < expirations && i < 64U; ++i) {
      latch.ISR_onTick(reg);
      timerLatch.ISR_onTick(totalEdgeUs);
    }
    const core::TachoTelemetry& t =
        useCapture ? task.sampleWithCapture(latch.read(), timerLatch.read()) : task.step(latch.read());
    const bool silent = wheelPrimed && nowUs - lastWheelFrameUs > silentAfterUs;
    if (silent != wheelSilent) {
      wheelSilent = silent;
      event(silent ? 5U : 11U, t.sampleIndex, 0U);
    }
    if (silent) {
      pendingFlags |= can::node_flag::kWheelSilent;
    }
    if ((t.status & core::status::kBandLow) != 0U) {
      event(1U, t.sampleIndex, t.count);
    }
    if ((t.status & core::status::kBandHigh) != 0U) {
      event(2U, t.sampleIndex, t.count);
    }
    const bool nowLatched = (t.status & core::status::kFaultLatched) != 0U;
    if (nowLatched != latched) {
      latched = nowLatched;
      event(nowLatched ? 3U : 4U, t.sampleIndex, t.consecutiveViolations);
    }
    if (port.stats().downEvents != lastDownEvents) {  // seen by a send rather than a receive
      lastDownEvents = port.stats().downEvents;
      pendingFlags |= can::node_flag::kInterfaceDown;
      event(7U, t.sampleIndex, 1U);
    }
    counters.txDropped = port.stats().txDropped + port.stats().txErrors;
    // the boundary as it happened: where the latched total was read, against the nominal tick
    counters.boundaryOffsetUs = wheelPrimed ? can::boundaryOffsetUs(expectedUs, totalFrameUs) : 0;
    counters.boundaryEdgeUs = totalEdgeUs;
    counters.wheelFrames = wheelFramesThisSample;
    wheelFramesThisSample = 0U;
    // TEL_EDGES: the count at the instant on the wheel's clock of the tick `edgesAge` sets ago,
    // from the edges known by now (a wheel frame late by up to that much still counts), then
    // this tick's instant and total for later
    const std::size_t slots = pastTicks.size();
    const PastTick& then = pastTicks[(setsSent + slots - edgesAge) % slots];
    const can::TickInstant ti = setsSent >= edgesAge && then.valid
                                    ? knownEdges.countAt(then.instantUs, then.total, then.edgeUs)
                                    : can::TickInstant{};
    counters.tickInstantUs = ti.instantUs;
    counters.tickStep = ti.step;
    counters.edgesAge = edgesAge;
    counters.edgeBeforeUs = ti.beforeUs;
    counters.edgeAfterUs = ti.afterUs;
    pastTicks[setsSent % slots] =
        PastTick{wheelPrimed && wheelClock.known(), wheelClock.toWheel(expectedUs), lastWheelCount, totalEdgeUs};
    counters.nodeFlags = static_cast<std::uint16_t>(pendingFlags | (realtime ? can::node_flag::kRealtime : 0U) |
                                                    (wheelPrimed ? can::node_flag::kBoundaryTimed : 0U));
    std::array<hal::CanFrame, can::kTelemetryFrames> fr{};
    can::encodeTelemetry(t, counters, telSeq++, fr);
    (void)port.sendBatch(fr.data(), static_cast<std::uint32_t>(fr.size()), 200U);  // one call for the set
    ++setsSent;
    pendingFlags = 0U;
    const std::uint32_t perSecond = cfg.samplePeriodUs >= 1000000U ? 1U : 1000000U / cfg.samplePeriodUs;
    if (t.sampleIndex % perSecond == 0U) {
      sendHeartbeat();
      sendConfig();
    }
  }
};

}  // namespace

int cmdFsw(int argc, char** argv) {
  std::optional<std::string> iface, summary;
  std::optional<std::int64_t> pulses, window, counterPeriod, maxRpm, maxAccel, silentMs;
  std::optional<double> ts, thetaE, duration;
  bool wantRealtime = false;
  std::optional<std::string> estimator;
  ArgParser ap("fsw",
               "[--can IFACE] [--pulses-per-rev P] [--ts S] [--window N] [--theta-e DEG] [--estimator NAME] "
               "[--realtime]",
               "The flight node: the flight core counting the wheel's WHEEL_COUNTER frames, sampled by a\n"
               "POSIX timer, with the monitor; telemetry, events and heartbeat on the bus\n"
               "(docs/can-protocol.md). Runs until SIGINT/SIGTERM or --duration.\n"
               "Exit status: 0 done, 1 the bus or the timer failed, 2 a bad option or configuration.");
  ap.text("--can", "IFACE", "CAN interface (default vcan0)", iface);
  ap.integer("--pulses-per-rev", "P", "tacho pulses per revolution (default 18)", pulses);
  ap.real("--ts", "S", "sampling period, seconds (default 0.1)", ts);
  ap.integer("--window", "N", "moving-average window (default 18)", window);
  ap.real("--theta-e", "DEG", "misplacement bound the monitor allows (default 1; 0: ideal tacho)", thetaE);
  ap.integer("--max-rpm", "RPM", "fastest the wheel can spin (default 10000)", maxRpm);
  ap.integer("--max-accel", "RPM_PER_S",
             "largest |dw/dt| the wheel can do: the monitor's drift allowance (default 100 rpm/s)", maxAccel);
  ap.integer("--counter-period-us", "US", "the wheel's WHEEL_COUNTER period (default 1000)", counterPeriod);
  std::optional<std::int64_t> tickTiming;
  ap.integer("--tick-timing-us", "US",
             "tick-timing bound: latched counter age + timer lateness allowed (default: counter period + 2000)",
             tickTiming);
  ap.integer("--wheel-silent-ms", "MS", "no wheel frame for this long: the wheel is silent (default 50)", silentMs);
  ap.text("--estimator", "NAME",
          "moving_average (default: counts only), or a capture estimator fed from the wheel's WHEEL_EDGES "
          "(rwtacho wheel --edge-events): calibrated, t_method, mt_method",
          estimator);
  ap.flag("--realtime", "run the sampling task SCHED_FIFO when permitted (a warning otherwise)", wantRealtime);
  ap.real("--duration", "S", "stop after S seconds", duration);
  ap.text("--summary", "FILE", "write the node's counters as key=value lines at exit", summary);
  switch (ap.parse(argc, argv, 2)) {
    case ArgParser::Result::Help: std::fputs(ap.message().c_str(), stdout); return 0;
    case ArgParser::Result::Error: return usageError("fsw", ap.message());
    case ArgParser::Result::Ok: break;
  }
  static FswNode n;  // large (the moving-average window): static, not on the stack
  n.cfg = core::defaultConfig();
  n.cfg.pulsesPerRev = static_cast<std::uint32_t>(pulses.value_or(18));
  const double tsSec = ts.value_or(0.1);
  if (!(tsSec > 0.0) || tsSec > 2.0) {
    return usageError("fsw", "--ts must be in (0, 2] seconds");
  }
  n.cfg.samplePeriodUs = static_cast<std::uint32_t>(std::llround(tsSec * 1e6));
  n.edgesAge = FswNode::edgesAgeFor(n.cfg.samplePeriodUs);
  n.cfg.windowSamples = static_cast<std::uint16_t>(window.value_or(18));
  const double th = thetaE.value_or(1.0);
  if (!(th >= 0.0 && th < 360.0)) {
    return usageError("fsw", "--theta-e must be 0..360 degrees");
  }
  n.cfg.thetaEMilliDeg = static_cast<std::uint32_t>(std::llround(th * 1000.0));
  n.cfg.tachoModel = th > 0.0 ? core::TachoModel::Nonuniform : core::TachoModel::Ideal;
  n.cfg.maxRpm = static_cast<std::uint32_t>(maxRpm.value_or(10000));
  if (maxAccel && (*maxAccel < 0 || *maxAccel > UINT32_MAX)) {
    return usageError("fsw", "--max-accel must be a non-negative number of rpm/s");
  }
  if (maxAccel) {
    n.cfg.maxAccelRpmPerSec = static_cast<std::uint32_t>(*maxAccel);
  }
  n.cfg.counterWidthBits = 32U;
  n.counterPeriodUs = static_cast<std::uint32_t>(counterPeriod.value_or(1000));
  n.tickTimingBoundUs =
      static_cast<std::uint32_t>(tickTiming.value_or(static_cast<std::int64_t>(n.counterPeriodUs) + 2000));
  n.cfg.tickTimingUs = n.tickTimingBoundUs;  // the band covers the node's measured-and-checked tick timing
  const std::string est = estimator.value_or("moving_average");
  if (est == "calibrated") {
    n.cfg.estimator = core::EstimatorKind::Calibrated;
  } else if (est == "t_method") {
    n.cfg.estimator = core::EstimatorKind::TMethod;
  } else if (est == "mt_method") {
    n.cfg.estimator = core::EstimatorKind::MtMethod;
  } else if (est != "moving_average") {
    return usageError("fsw",
                      "--estimator must be moving_average, calibrated, t_method or mt_method, not '" + est + "'");
  }
  n.useCapture = n.cfg.estimator != core::EstimatorKind::MovingAverage;
  if (n.useCapture) {
    n.task.attachCapture(&n.capture);  // the wheel's clock is the capture timer
  }
  n.silentAfterUs = static_cast<std::uint64_t>(silentMs.value_or(50)) * 1000U;
  const core::ConfigError ce = n.task.configure(n.cfg);
  if (ce != core::ConfigError::Ok) {
    return usageError("fsw", std::string("the flight core refuses this configuration: ") + core::configErrorName(ce));
  }
  if (!can_node::openBus("fsw", n.port, iface.value_or("vcan0"))) {
    return 1;
  }
  if (wantRealtime) {
    sched_param sp{};
    sp.sched_priority = 50;
    n.realtime = ::sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    if (!n.realtime) {
      std::fprintf(stderr,
                   "rwtacho fsw: warning: SCHED_FIFO not permitted; running SCHED_OTHER (tick timing bound "
                   "still applies)\n");
    }
  }
  const int tfd = can_node::periodicTimer(n.cfg.samplePeriodUs);
  if (tfd < 0) {
    std::fprintf(stderr, "rwtacho fsw: error: timerfd failed\n");
    return 1;
  }
  can_node::installStopHandlers();
  n.startUs = can_node::monotonicUs();
  std::uint64_t tickBaseUs = n.startUs, ticks = 0U;
  const std::uint64_t endUs = duration ? n.startUs + static_cast<std::uint64_t>(*duration * 1e6) : 0U;
  n.sendHeartbeat();
  n.sendConfig();
  // The bus is read at every tick (the freshest counter before the tick latches it) and in
  // between at most every kBusReadPeriodUs: the frames' times are the kernel's receive
  // timestamps, not the time they are read, so reading five frames at once costs no accuracy and
  // saves four wake-ups (each a poll and a receive system call: the node's main cost per frame).
  // Commands wait at most that long; the receive queue holds far more than a period's frames.
  constexpr std::uint64_t kBusReadPeriodUs = 5000U;
  std::uint64_t lastDrainUs = 0U;
  for (std::uint64_t nowUs = can_node::monotonicUs(); !can_node::stopRequested() && (endUs == 0U || nowUs < endUs);
       nowUs = can_node::monotonicUs()) {
    const bool busDue = nowUs - lastDrainUs >= kBusReadPeriodUs;
    // a negative descriptor is ignored by poll: until the bus is due, only the timer wakes the node
    pollfd p[2] = {{tfd, POLLIN, 0}, {busDue ? n.port.eventDescriptor() : -1, POLLIN, 0}};
    const std::uint64_t waitUs = busDue ? 200000U : kBusReadPeriodUs - (nowUs - lastDrainUs);
    const timespec wait{0, static_cast<long>(waitUs * 1000U)};
    const int r = ::ppoll(p, 2, &wait, nullptr);
    if (r < 0) {
      continue;
    }
    if (r == 0 && !busDue) {
      continue;  // the bus is due now: poll it
    }
    n.drainBus();  // the freshest counter before the tick latches it
    lastDrainUs = can_node::monotonicUs();
    if (n.rearm) {
      n.rearm = false;
      can_node::rearmTimer(tfd, n.cfg.samplePeriodUs);
      tickBaseUs = can_node::monotonicUs();
      ticks = 0U;
      continue;
    }
    if ((p[0].revents & POLLIN) == 0) {
      continue;
    }
    const std::uint64_t exp = can_node::readTimer(tfd);
    if (exp == 0U) {
      continue;
    }
    ticks += exp;
    n.onTick(exp, can_node::monotonicUs(), tickBaseUs + ticks * n.cfg.samplePeriodUs);
  }
  ::close(tfd);
  const auto& st = n.port.stats();
  const auto& t = n.task.telemetry();
  char buf[1280];
  std::snprintf(
      buf, sizeof buf,
      "samples=%u\ntelemetry_sets_sent=%llu\nevents_sent=%llu\nviolations_low=%u\nviolations_high=%u\n"
      "fault_latched=%d\nmax_consecutive_violations=%u\noverrun_ticks=%u\nrx_frames=%llu\nrx_dropped=%u\n"
      "bad_frames=%u\nwheel_frames_lost=%u\nwheel_frames_disordered=%u\nwheel_restarts=%llu\n"
      "tx_dropped=%u\ntx_errors=%u\ndown_events=%u\nerror_frames=%u\ncommands=%llu\nmax_tick_late_us=%u\n"
      "tick_timing_us=%u\ntick_timing_exceeded=%u\nmax_tick_timing_us=%llu\ntick_timing_p50_us=%llu\n"
      "tick_timing_p99_us=%llu\nrealtime=%d\nestimator=%s\nedge_frames=%llu\nedges_queued=%llu\ncpu_us=%llu\n",
      t.sampleIndex, static_cast<unsigned long long>(n.setsSent), static_cast<unsigned long long>(n.eventsSent),
      t.violationsLow, t.violationsHigh, n.latched ? 1 : 0, t.maxConsecutiveViolations, t.overrunTicks,
      static_cast<unsigned long long>(st.rxFrames), st.rxDropped, n.counters.badFrames, n.counters.wheelFramesLost,
      n.counters.wheelFramesDisordered, static_cast<unsigned long long>(n.wheelRestarts), st.txDropped, st.txErrors,
      st.downEvents, st.errorFrames, static_cast<unsigned long long>(n.commands), n.maxTickLateUs, n.tickTimingUs(),
      n.timingExceeded, static_cast<unsigned long long>(n.maxTimingUs),
      static_cast<unsigned long long>(n.timingStats.percentileUs(500U)),
      static_cast<unsigned long long>(n.timingStats.percentileUs(990U)), n.realtime ? 1 : 0, est.c_str(),
      static_cast<unsigned long long>(n.edgeFrames), static_cast<unsigned long long>(n.edgesQueued),
      static_cast<unsigned long long>(can_node::cpuTimeUs()));
  std::fputs(buf, stderr);
  if (summary) {
    // complete or absent: a node killed or out of disk never leaves a half summary
    io::AtomicFileWriter w(*summary);
    std::string err = w.error();
    if (err.empty()) {
      err = std::fputs(buf, w.file()) < 0 ? *summary + ": write failed" : w.commit();
    }
    if (!err.empty()) {
      std::fprintf(stderr, "rwtacho fsw: error: cannot write %s\n", err.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace rwtacho::cli
