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
constexpr double kMaxDurationSec = 1e9;  // 30 years: keeps every instant a finite double with room
// Edge effects may look ahead (edge_jitter: 8 sigma, sigma <= 1 s) and the stream starts one
// period early: the angle range check covers this much time beyond both ends of the run.
constexpr double kAngleCheckMarginSec = 10.0;
}  // namespace

model::AngleNdeg sampleAngleNdeg(const RunPlan& p, std::size_t n) {
  if (p.trajectory->isConstantSpeed()) {
    return p.startNdeg + static_cast<model::AngleNdeg>(n) * p.stepNdeg +
           std::llround(p.degPerSec * p.sampleDeviation[n] * static_cast<double>(model::kNdegPerDeg));
  }
  return model::toNdeg(p.trajectory->angleDeg(p.sampleTimes[n]));
}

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
  if (!std::isfinite(s.phaseDeg) || std::fabs(s.phaseDeg) > 1e6) {
    return "--phase must be a finite angle within +-1e6 deg (got " + effects::formatReal(s.phaseDeg) + ")";
  }
  if (s.samples < 1 || s.samples > kMaxSamples) {
    return "--samples must be 1.." + std::to_string(kMaxSamples) + " (got " + std::to_string(s.samples) + ")";
  }
  if (!(s.durationSec() <= kMaxDurationSec)) {
    return "the run is too long: " + std::to_string(s.samples) + " samples x " + effects::formatReal(s.tsSec) +
           " s = " + effects::formatReal(s.durationSec()) + " s (at most " + effects::formatReal(kMaxDurationSec) +
           " s)";
  }
  std::set<std::string> seen;
  for (const EffectInstance& e : req.effects) {
    const std::string n = e.effect->name();
    if (e.effect->singleInstance() && seen.count(n) != 0) {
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
  // Exact angles are int64 nanodegrees: refuse a run that would leave their range (signed
  // overflow) instead of producing garbage. The angle is monotone, so its ends bound it.
  const double reachDeg = std::max(
      std::fabs(out.trajectory->angleDeg(std::min(0.0, out.sampleTimes.front()) - s.tsSec - kAngleCheckMarginSec)),
      std::fabs(out.trajectory->angleDeg(out.sampleTimes.back() + s.tsSec + kAngleCheckMarginSec)));
  if (!(reachDeg <= kMaxAbsAngleDeg)) {
    return "the run turns the wheel through " + effects::formatReal(reachDeg) +
           " deg, beyond the exact angle range of +-" + effects::formatReal(kMaxAbsAngleDeg) +
           " deg (int64 nanodegrees, 2.5e7 revolutions): use fewer samples or a lower speed";
  }
  out.degPerSec = s.rpm * kDegPerSecPerRpm;
  out.startNdeg = model::toNdeg(s.phaseDeg);
  out.stepNdeg = model::toNdeg(out.degPerSec * s.tsSec);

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

EdgeStream::EdgeStream(const SimRequest& req, const RunPlan& plan)
    : plan_(plan), terminal_(std::make_unique<Terminal>()) {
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

  // Which pulse sits at each sorted position: the geometry sorts the P misplaced positions, and
  // a pulse with a large negative offset (pulse 0 at -1 deg = 359 deg) moves to the end.
  const std::size_t p = static_cast<std::size_t>(plan_.geometry.pulsesPerRev());
  const model::PulseGeometry ideal = model::PulseGeometry::ideal(static_cast<int>(p));
  std::vector<std::pair<model::AngleNdeg, std::int32_t>> pos(p);
  for (std::size_t k = 0; k < p; ++k) {
    const double d = k < plan_.offsetsDeg.size() ? plan_.offsetsDeg[k] : 0.0;
    pos[k] = {model::floorMod(ideal.sortedPosition(k) + model::toNdeg(d), model::kNdegPerRev),
              static_cast<std::int32_t>(k)};
  }
  std::sort(pos.begin(), pos.end());
  pulseOfSorted_.resize(p);
  for (std::size_t i = 0; i < p; ++i) {
    pulseOfSorted_[i] = pos[i].second;
  }

  const effects::Trajectory& traj = *plan_.trajectory;
  direction_ = traj.direction();
  constantSpeed_ = traj.isConstantSpeed();
  startNdeg_ = model::toNdeg(traj.startDeg());
  secPerNdeg_ = plan_.degPerSec != 0.0 ? 1.0 / (plan_.degPerSec * static_cast<double>(model::kNdegPerDeg)) : 0.0;
  // Start a little before the first sampling instant so stateful edge effects are warmed up.
  const double t0 = std::min(0.0, plan_.sampleTimes.front()) - lookahead_ - req.setup.tsSec;
  const model::AngleNdeg a0 = model::toNdeg(traj.angleDeg(t0));
  const std::int64_t c0 = plan_.geometry.cumulative(a0);
  // forward: the first pulse above a0 is number c0; reverse: the last one at or below a0
  const std::int64_t first = direction_ >= 0 ? c0 : c0 - 1;
  const auto np = static_cast<std::int64_t>(p);
  const std::int64_t rev = model::floorDiv(first, np);
  nextIndex_ = static_cast<std::size_t>(first - rev * np);
  revBaseNdeg_ = rev * model::kNdegPerRev;
  bin_ = 0;
  binAngle_ = sampleAngleNdeg(plan_, 0);
}

EdgeStream::~EdgeStream() = default;

void EdgeStream::advanceBin() {
  ++bin_;
  if (bin_ < plan_.sampleTimes.size()) {
    binAngle_ = sampleAngleNdeg(plan_, bin_);
  }
}

void EdgeStream::generateRawUntil(double tSec) {
  if (tSec <= generatedUntil_) {
    return;
  }
  if (direction_ != 0) {
    const effects::Trajectory& traj = *plan_.trajectory;
    const std::vector<double>& tau = plan_.sampleTimes;
    const std::size_t lastBin = tau.size() - 1;  // N
    const std::size_t p = pulseOfSorted_.size();
    for (;;) {
      const model::AngleNdeg a = revBaseNdeg_ + plan_.geometry.sortedPosition(nextIndex_);
      double t = constantSpeed_ ? static_cast<double>(a - startNdeg_) * secPerNdeg_ : traj.timeOfAngle(model::toDeg(a));
      // Which sample the pulse belongs to is decided on the integer angle grid (the fast path's
      // rule); the computed time is then kept inside that sample's interval (tau_(n-1), tau_n],
      // so a pulse exactly on a sample angle is never lost to a rounding of its time.
      if (direction_ > 0) {
        while (bin_ <= lastBin && a > binAngle_) {
          advanceBin();
        }
      } else {
        while (bin_ <= lastBin && a < binAngle_) {
          advanceBin();
        }
      }
      if (bin_ <= lastBin) {
        t = std::min(t, tau[bin_]);
      }
      if (bin_ > 0 && !(t > tau[bin_ - 1])) {
        t = std::nextafter(tau[bin_ - 1], std::numeric_limits<double>::infinity());
      }
      t = std::max(t, lastRawT_);  // root tolerance must not reorder two close pulses
      if (t > tSec) {
        break;
      }
      lastRawT_ = t;
      head_->accept(effects::Edge{t, pulseOfSorted_[nextIndex_]});
      if (direction_ > 0) {
        if (++nextIndex_ == p) {
          nextIndex_ = 0;
          revBaseNdeg_ += model::kNdegPerRev;
        }
      } else {
        if (nextIndex_ == 0) {
          nextIndex_ = p;
          revBaseNdeg_ -= model::kNdegPerRev;
        }
        --nextIndex_;
      }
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
    // Forward: sample n counts the pulses in (A_(n-1), A_n] = C(A_n) - C(A_(n-1)).
    // Reverse: the mirror image, [A_n, A_(n-1)): C counts p <= phi, so shift both ends by one
    // nanodegree to count p < phi. (A pulse is then counted when it is crossed inside
    // (tau_(n-1), tau_n] in both directions.)
    const bool forward = p.degPerSec >= 0.0;
    const model::AngleNdeg shift = forward ? 0 : 1;
    std::int64_t prev = p.geometry.cumulative(sampleAngleNdeg(p, 0) - shift);
    for (std::size_t i = 1; i <= n; ++i) {
      const std::int64_t c = p.geometry.cumulative(sampleAngleNdeg(p, i) - shift);
      out.counts[i - 1] = forward ? c - prev : prev - c;
      prev = c;
      if (req.progress && i % progressEvery == 0) {
        req.progress(static_cast<double>(i) / static_cast<double>(n));
      }
    }
    out.geometryLookups = n + 1;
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
        ++out.edges;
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
