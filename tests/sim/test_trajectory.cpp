// The wheel trajectory (effects/trajectory.hpp): its angle against closed-form integrals, and
// the inversion timeOfAngle(angleDeg(t)) == t to kTimeTolSec over every kind of term, forward
// and reverse.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <memory>
#include <string>

#include "rwtacho/effects/registry.hpp"
#include "rwtacho/effects/rng.hpp"
#include "rwtacho/effects/trajectory.hpp"
#include "sim_test_support.hpp"

namespace rwtacho {
namespace {

using effects::Trajectory;
constexpr double kPi = 3.141592653589793;

/// A trajectory built through the effects, exactly as plan() builds it.
std::unique_ptr<Trajectory> build(double rpm, double phase, double tEnd,
                                  const std::vector<std::pair<std::string, std::map<std::string, std::string>>>& fx) {
  effects::SimSetup s;
  s.rpm = rpm;
  s.phaseDeg = phase;
  s.samples = 1;
  auto t = std::make_unique<Trajectory>(rpm, phase);
  for (const auto& [name, kv] : fx) {
    const effects::Effect* e = effects::findEffect(name);
    EXPECT_NE(e, nullptr);
    const effects::Params p(kv);
    EXPECT_EQ(e->checkForSimulation(p, s), "");
    EXPECT_EQ(e->simTrajectory(p, s, *t), "");
  }
  EXPECT_EQ(t->finalize(tEnd), "");
  return t;
}

/// Inversion error over random instants (and the segment ends) of [-1, tEnd + 1], seconds.
double worstInversionError(const Trajectory& traj, double tEnd, const std::vector<double>& special) {
  effects::Rng rng(31);
  std::vector<double> ts = special;
  for (int i = 0; i < 3000; ++i) {
    ts.push_back(rng.uniform(-1.0, tEnd + 1.0));
  }
  for (double b : special) {
    for (double d : {-1e-9, -1e-12, 1e-12, 1e-9}) {
      ts.push_back(b + d);
    }
  }
  double worst = 0.0;
  for (double t : ts) {
    worst = std::max(worst, std::fabs(traj.timeOfAngle(traj.angleDeg(t)) - t));
  }
  return worst;
}

struct InversionCase {
  const char* what;
  double rpm;
  std::vector<std::pair<std::string, std::map<std::string, std::string>>> fx;
  std::vector<double> breaks;
};

TEST(SimTrajectory, InversionWithinTimeToleranceForEveryTerm) {
  const std::string profile = ::testing::TempDir() + "/traj_profile.csv";
  std::ofstream(profile) << "t,rpm\n0,100\n3,2500\n7,40\n9.5,900\n";
  const InversionCase cases[] = {
      {"constant", 1234.5, {}, {}},
      {"ramp", 50.0, {{"acceleration", {{"rate", "300"}, {"start", "1"}, {"duration", "5"}}}}, {1.0, 6.0}},
      {"deceleration", 3000.0, {{"acceleration", {{"rate", "-290"}}}}, {}},
      {"step", 200.0, {{"acceleration", {{"step", "1500"}, {"at", "4.5"}}}}, {4.5}},
      {"sine", 600.0, {{"acceleration", {{"sine_amp", "450"}, {"sine_period", "0.7"}, {"sine_phase", "10"}}}}, {}},
      {"ramp+sine", 100.0, {{"acceleration", {{"rate", "40"}, {"sine_amp", "60"}, {"sine_period", "1.3"}}}}, {}},
      {"profile", 1.0, {{"acceleration", {{"profile", profile}}}}, {3.0, 7.0, 9.5}},
      {"ripple", 500.0, {{"speed_ripple", {{"k", "6"}, {"fraction", "0.3"}, {"phase", "20"}}}}, {}},
      {"ripple+ramp+sine",
       800.0,
       {{"speed_ripple", {{"k", "1"}, {"fraction", "0.5"}}},
        {"acceleration", {{"rate", "25"}, {"sine_amp", "100"}, {"sine_period", "2"}}}},
       {}},
      {"reverse constant", -700.0, {}, {}},
      {"reverse ramp", -50.0, {{"acceleration", {{"rate", "-300"}, {"start", "2"}}}}, {2.0}},
      {"reverse step", -2000.0, {{"acceleration", {{"step", "1800"}, {"at", "3"}}}}, {3.0}},
      {"reverse sine+ripple",
       -900.0,
       {{"acceleration", {{"sine_amp", "300"}, {"sine_period", "0.5"}}},
        {"speed_ripple", {{"k", "4"}, {"fraction", "0.2"}}}},
       {}},
  };
  for (const InversionCase& c : cases) {
    const auto traj = build(c.rpm, 12.5, 10.0, c.fx);
    std::vector<double> special = c.breaks;
    special.push_back(0.0);
    special.push_back(10.0);
    EXPECT_LE(worstInversionError(*traj, 10.0, special), effects::kTimeTolSec) << c.what;
  }
}

TEST(SimTrajectory, AngleOfARampIsTheClosedFormIntegral) {
  const auto traj = build(100.0, 5.0, 10.0, {{"acceleration", {{"rate", "30"}, {"start", "2"}, {"duration", "4"}}}});
  auto expected = [](double t) {  // deg: 600 t, plus 6 * 30/2 (t-2)^2 on the ramp, then linear
    double a = 5.0 + 600.0 * t;
    if (t > 2.0) {
      const double r = std::min(t, 6.0) - 2.0;
      a += 90.0 * r * r + (t > 6.0 ? 6.0 * 120.0 * (t - 6.0) : 0.0);
    }
    return a;
  };
  for (double t : {0.0, 1.0, 2.0, 3.3, 6.0, 8.7, 10.0}) {
    EXPECT_NEAR(traj->angleDeg(t), expected(t), 1e-9) << t;
  }
  EXPECT_DOUBLE_EQ(traj->speedRpm(4.0), 160.0);
  EXPECT_DOUBLE_EQ(traj->speedRpm(9.0), 220.0);
}

TEST(SimTrajectory, AngleOfASineIsTheClosedFormIntegral) {
  const auto traj =
      build(300.0, 0.0, 10.0, {{"acceleration", {{"sine_amp", "100"}, {"sine_period", "2"}, {"sine_phase", "90"}}}});
  for (double t : {0.0, 0.25, 1.0, 3.7, 9.99}) {
    // 6 * (300 t - 100 * 2/(2 pi) (cos(pi t + pi/2) - cos(pi/2)))
    const double expected = 6.0 * (300.0 * t - 100.0 / kPi * (std::cos(kPi * t + kPi / 2.0)));
    EXPECT_NEAR(traj->angleDeg(t), expected, 1e-9) << t;
    EXPECT_NEAR(traj->speedRpm(t), 300.0 + 100.0 * std::cos(kPi * t), 1e-9) << t;
  }
}

// Before t = 0 and after the end the wheel keeps its end speeds (edge streams start a period
// early and look ahead past the last sample). A ramp from t = 0 must not be extrapolated back.
TEST(SimTrajectory, HoldsTheEndSpeedsOutsideTheRun) {
  const auto traj = build(10.0, 0.0, 1.0, {{"acceleration", {{"rate", "1000"}}}});
  EXPECT_DOUBLE_EQ(traj->speedRpm(-0.5), 10.0);
  EXPECT_NEAR(traj->angleDeg(-0.1), -6.0, 1e-12);
  EXPECT_NEAR(traj->timeOfAngle(-6.0), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(traj->speedRpm(2.0), 1010.0);
  const double atEnd = traj->angleDeg(1.0);  // 60 + 3000 = 3060 deg
  EXPECT_NEAR(atEnd, 3060.0, 1e-9);
  EXPECT_NEAR(traj->angleDeg(1.5), atEnd + 0.5 * 6060.0, 1e-9);
  EXPECT_NEAR(traj->timeOfAngle(atEnd + 6060.0), 2.0, 1e-12);
  // a deceleration to just above 0 at the end: the run is legal and the angle keeps increasing
  const auto slow = build(100.0, 0.0, 10.0, {{"acceleration", {{"rate", "-9.99"}}}});
  EXPECT_GT(slow->angleDeg(30.0), slow->angleDeg(10.0));
  EXPECT_EQ(slow->direction(), 1);
}

TEST(SimTrajectory, DirectionAndZeroCrossingChecks) {
  EXPECT_EQ(build(100.0, 0.0, 1.0, {})->direction(), 1);
  EXPECT_EQ(build(-100.0, 0.0, 1.0, {})->direction(), -1);
  EXPECT_EQ(build(0.0, 0.0, 1.0, {})->direction(), 0);
  Trajectory t(100.0, 0.0);
  t.addRamp(0.0, 0.0, -20.0);
  const std::string err = t.finalize(6.0);  // 100 -> -20 rpm
  EXPECT_NE(err.find("reaches or crosses 0 rpm"), std::string::npos) << err;
  EXPECT_NE(err.find("-20"), std::string::npos) << "names the range: " << err;
}

TEST(SimTrajectory, MeanSpeedOfARampIsItsMiddleSpeed) {
  const auto traj = build(100.0, 0.0, 10.0, {{"acceleration", {{"rate", "10"}}}});
  EXPECT_NEAR(traj->meanRpm(), 150.0, 1e-9);
}

}  // namespace
}  // namespace rwtacho
