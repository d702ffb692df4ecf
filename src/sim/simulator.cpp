#include "rwtacho/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>

namespace rwtacho::sim {

namespace {
constexpr std::size_t kMaxSamples = 200'000'000;
constexpr double kDegPerSecPerRpm = 6.0;
}  // namespace

std::string plan(const SimRequest& req, RunPlan& out) {
  const effects::SimSetup& s = req.setup;
  if (s.pulsesPerRev < 1) {
    return "--pulses-per-rev must be at least 1 (got " + std::to_string(s.pulsesPerRev) + ")";
  }
  if (s.pulsesPerRev > static_cast<int>(model::kMaxPulses)) {
    return "--pulses-per-rev must be at most " + std::to_string(model::kMaxPulses);
  }
  if (!(s.tsSec > 0.0) || !std::isfinite(s.tsSec)) {
    return "--ts must be a positive number of seconds (got " + effects::formatReal(s.tsSec) + ")";
  }
  if (!std::isfinite(s.rpm) || std::fabs(s.rpm) > 1e6) {
    return "--rpm must be a finite speed within +-1e6 rpm";
  }
  if (s.samples < 1 || s.samples > kMaxSamples) {
    return "--samples must be 1.." + std::to_string(kMaxSamples) + " (got " + std::to_string(s.samples) + ")";
  }
  std::set<std::string> seen;
  for (const EffectInstance& e : req.effects) {
    const std::string n = e.effect->name();
    if ((n == "nonuniformity" || n == "counter_width") && seen.count(n) != 0) {
      return n + " given twice: combine its parameters into one --effect";
    }
    seen.insert(n);
    const std::string err = e.effect->checkForSimulation(e.params, s);
    if (!err.empty()) {
      return err;
    }
  }

  // geometry
  out.offsetsDeg.assign(static_cast<std::size_t>(s.pulsesPerRev), 0.0);
  for (const EffectInstance& e : req.effects) {
    effects::Rng rng = effects::Rng::forStream(s.seed, e.effect->name());
    e.effect->simGeometry(e.params, s, rng, out.offsetsDeg);
  }
  if (model::PulseGeometry::withOffsets(out.offsetsDeg.data(), out.offsetsDeg.size(), out.geometry) !=
      model::GeometryError::Ok) {
    return "invalid pulse geometry";
  }

  // sample clock: tau_n starts nominal and each sample-clock effect moves it (in the given order)
  out.sampleTimes.resize(s.samples + 1);
  for (std::size_t n = 0; n <= s.samples; ++n) {
    out.sampleTimes[n] = static_cast<double>(n) * s.tsSec;
  }
  for (const EffectInstance& e : req.effects) {
    effects::Rng rng = effects::Rng::forStream(s.seed, e.effect->name() + "/clock");
    e.effect->simSampleTimes(e.params, s, rng, out.sampleTimes);
  }
  out.sampleDeviation.resize(out.sampleTimes.size());
  for (std::size_t n = 0; n <= s.samples; ++n) {
    if (n > 0 && !(out.sampleTimes[n] > out.sampleTimes[n - 1])) {
      return "sampling instants are not increasing at sample " + std::to_string(n);
    }
    out.sampleDeviation[n] = out.sampleTimes[n] - static_cast<double>(n) * s.tsSec;
  }

  // trajectory
  out.trajectory = std::make_unique<effects::Trajectory>(s.rpm, s.phaseDeg);
  for (const EffectInstance& e : req.effects) {
    const std::string err = e.effect->simTrajectory(e.params, s, *out.trajectory);
    if (!err.empty()) {
      return err;
    }
  }
  const std::string terr = out.trajectory->finalize(out.sampleTimes.back() + s.tsSec);
  if (!terr.empty()) {
    return terr;
  }

  bool edgeEffects = false;
  out.counterBits = 32U;
  for (const EffectInstance& e : req.effects) {
    edgeEffects = edgeEffects || e.effect->actsOnEdges();
    out.counterBits = std::min(out.counterBits, e.effect->counterBits(e.params));
  }
  out.fastPath = out.trajectory->isConstantSpeed() && !edgeEffects;
  return "";
}

// ------------------------------------------------------------------------------------------------
// EdgeStream
// ------------------------------------------------------------------------------------------------

class EdgeStream::Terminal final : public effects::EdgeSink {
 public:
  void accept(const effects::Edge& e) override { buf.push_back(e); }
  void flushUntil(double) override {}
  std::deque<effects::Edge> buf;
};

EdgeStream::EdgeStream(const SimRequest& req, const RunPlan& plan) : plan_(plan), terminal_(std::make_unique<Terminal>()) {
  std::vector<const EffectInstance*> edgeFx;
  for (const EffectInstance& e : req.effects) {
    if (e.effect->actsOnEdges()) {
      edgeFx.push_back(&e);
    }
  }
  std::stable_sort(edgeFx.begin(), edgeFx.end(), [](const EffectInstance* a, const EffectInstance* b) {
    return a->effect->edgeStageOrder() < b->effect->edgeStageOrder();
  });
  rngs_.reserve(edgeFx.size());  // the stages keep pointers into rngs_
  for (const EffectInstance* e : edgeFx) {
    rngs_.push_back(effects::Rng::forStream(req.setup.seed, e->effect->name() + "/edges"));
  }
  effects::EdgeSink* next = terminal_.get();
  stages_.resize(edgeFx.size());
  for (std::size_t i = edgeFx.size(); i-- > 0;) {
    stages_[i] = edgeFx[i]->effect->makeEdgeStage(edgeFx[i]->params, req.setup, &rngs_[i], next);
    lookahead_ += stages_[i]->lookaheadSec();
    next = stages_[i].get();
  }
  head_ = next;

  const effects::Trajectory& traj = *plan_.trajectory;
  direction_ = traj.direction();
  constantSpeed_ = traj.isConstantSpeed();
  startDeg_ = traj.startDeg();
  degPerSec_ = traj.rpm0() * kDegPerSecPerRpm;
  // Start a little before the first sampling instant so stateful edge effects are warmed up.
  const double t0 = std::min(0.0, plan_.sampleTimes.front()) - lookahead_ - req.setup.tsSec;
  const model::AngleNdeg a0 = model::toNdeg(traj.angleDeg(t0));
  const std::int64_t c0 = plan_.geometry.cumulative(a0);
  nextPulse_ = direction_ >= 0 ? c0 : c0 - 1;
}

EdgeStream::~EdgeStream() = default;

void EdgeStream::generateRawUntil(double tSec) {
  if (tSec <= generatedUntil_) {
    return;
  }
  if (direction_ != 0) {
    const effects::Trajectory& traj = *plan_.trajectory;
    const auto p = static_cast<std::int64_t>(plan_.geometry.pulsesPerRev());
    const model::AngleNdeg startNdeg = model::toNdeg(startDeg_);
    const double secPerNdeg = 1.0 / (degPerSec_ * static_cast<double>(model::kNdegPerDeg));
    for (;;) {
      const model::AngleNdeg a = plan_.geometry.pulseAngle(nextPulse_);
      const double t = constantSpeed_ ? static_cast<double>(a - startNdeg) * secPerNdeg : traj.timeOfAngle(model::toDeg(a));
      if (t > tSec) {
        break;
      }
      head_->accept(effects::Edge{t, static_cast<std::int32_t>(model::floorMod(nextPulse_, p))});
      nextPulse_ += direction_;
    }
  }
  head_->flushUntil(tSec);
  generatedUntil_ = tSec;
}

void EdgeStream::emitUntil(double tSec, const std::function<void(const effects::Edge&)>& fn) {
  generateRawUntil(tSec + lookahead_);
  auto& buf = terminal_->buf;
  while (!buf.empty() && buf.front().tSec <= tSec) {
    fn(buf.front());
    buf.pop_front();
    ++emitted_;
  }
}

// ------------------------------------------------------------------------------------------------
// simulate
// ------------------------------------------------------------------------------------------------

std::string simulate(const SimRequest& req, SimResult& out, EdgeObserver* observer) {
  RunPlan p;
  const std::string err = plan(req, p);
  if (err.empty() == false) {
    return err;
  }
  const effects::SimSetup& s = req.setup;
  const std::size_t n = s.samples;
  out = SimResult{};
  out.offsetsDeg = p.offsetsDeg;
  out.counts.assign(n, 0);
  out.tNominal.resize(n);
  out.refRpm.resize(n);
  const std::size_t progressEvery = std::max<std::size_t>(n / 100, 1U << 16);

  if (p.fastPath && observer == nullptr && !req.forceEdgePath) {
    out.fastPath = true;
    const double w = s.rpm * kDegPerSecPerRpm;
    const model::AngleNdeg start = model::toNdeg(s.phaseDeg);
    const model::AngleNdeg step = model::toNdeg(w * s.tsSec);
    auto phi = [&](std::size_t i) {
      return start + static_cast<model::AngleNdeg>(i) * step +
             std::llround(w * p.sampleDeviation[i] * static_cast<double>(model::kNdegPerDeg));
    };
    std::int64_t prev = p.geometry.cumulative(phi(0));
    for (std::size_t i = 1; i <= n; ++i) {
      const std::int64_t c = p.geometry.cumulative(phi(i));
      out.counts[i - 1] = (w >= 0.0) ? c - prev : prev - c;
      prev = c;
      if (req.progress && i % progressEvery == 0) {
        req.progress(static_cast<double>(i) / static_cast<double>(n));
      }
    }
  } else {
    EdgeStream stream(req, p);
    std::size_t tick = 0;  // next sampling instant to pass
    bool done = false;
    auto onEdge = [&](const effects::Edge& e) {
      if (done) {
        return;
      }
      while (tick <= n && e.tSec > p.sampleTimes[tick]) {
        if (observer != nullptr) {
          observer->onTick(tick, p.sampleTimes[tick]);
        }
        ++tick;
      }
      if (tick > n) {
        done = true;
        return;
      }
      if (tick > 0) {
        ++out.counts[tick - 1];
      }
      if (observer != nullptr) {
        observer->onEdge(e);
      }
    };
    constexpr std::size_t kChunk = 1024;
    for (std::size_t i = 0; i <= n; i += kChunk) {
      stream.emitUntil(p.sampleTimes[std::min(n, i + kChunk)], onEdge);
      if (req.progress && i % progressEvery < kChunk && i > 0) {
        req.progress(static_cast<double>(i) / static_cast<double>(n));
      }
    }
    while (tick <= n) {
      if (observer != nullptr) {
        observer->onTick(tick, p.sampleTimes[tick]);
      }
      ++tick;
    }
    out.edges = stream.emitted();
  }
  for (const EffectInstance& e : req.effects) {
    e.effect->simCounts(e.params, s, out.counts);
  }
  for (std::size_t i = 1; i <= n; ++i) {
    out.tNominal[i - 1] = static_cast<double>(i) * s.tsSec;
    out.refRpm[i - 1] = p.trajectory->speedRpm(p.sampleTimes[i]);
  }
  if (req.progress) {
    req.progress(1.0);
  }
  return "";
}

}  // namespace rwtacho::sim
