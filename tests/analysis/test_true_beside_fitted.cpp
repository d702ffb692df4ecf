// "True beside fitted" without effect names (issue 13, part 3): the simulation's truth comes from
// each effect (Effect::trueParams), and the HTML report's per-pulse chart and parameter table
// follow the terms' traits (FittedParam::perPulse, AnalysisResult::offsetsEffect), so an effect
// that places the pulses under another name gets the same report as nonuniformity.
#include <gtest/gtest.h>
#include <string>
#include <vector>

#include "rwtacho/analysis/diagnose.hpp"
#include "rwtacho/analysis/html_report.hpp"
#include "rwtacho/effects/registry.hpp"
#include "sim_truth.hpp"

namespace an = rwtacho::analysis;
namespace fx = rwtacho::effects;
namespace sim = rwtacho::sim;

namespace {

/// A pulse-placing effect that is not the library's: the simulation half reports the offsets
/// it drew under its own keys.
class WobblyDisc final : public fx::Effect {
 public:
  std::string name() const override { return "wobbly_disc"; }
  std::string summary() const override { return "test effect"; }
  std::string signature() const override { return ""; }
  std::vector<fx::ParamSpec> params() const override { return {}; }
  std::vector<std::pair<std::string, double>> trueParams(const fx::Params& /*p*/,
                                                         const std::vector<double>& offsetsDeg) const override {
    std::vector<std::pair<std::string, double>> out;
    for (std::size_t k = 0; k < offsetsDeg.size(); ++k) {
      out.emplace_back("slot" + std::to_string(k), offsetsDeg[k]);
    }
    return out;
  }
};

an::AnalysisResult resultWithOffsets(const std::string& effect, const std::vector<double>& d) {
  an::AnalysisResult r;
  r.offsetsEffect = effect;
  r.offsetsDeg = d;
  r.offsetErrDeg.assign(d.size(), 0.01);
  std::vector<fx::FittedParam> ps{fx::FittedParam{"amplitude", 0.4, 0.01, "deg"}};
  for (std::size_t k = 0; k < d.size(); ++k) {
    ps.push_back(fx::FittedParam{"slot" + std::to_string(k), d[k], 0.01, "deg", true});
  }
  r.finalParams.emplace_back(effect, ps);
  return r;
}

}  // namespace

TEST(TrueBesideFitted, EachEffectGivesItsOwnTruth) {
  const WobblyDisc wobbly;
  sim::SimRequest req;
  fx::Params missed;
  missed.set("p", "0.02");
  req.effects.push_back(sim::EffectInstance{&wobbly, {}});
  req.effects.push_back(sim::EffectInstance{fx::findEffect("missed_pulses"), missed});
  req.effects.push_back(sim::EffectInstance{fx::findEffect("nonuniformity"), {}});
  sim::SimResult res;
  res.offsetsDeg = {0.5, -0.25, 0.25, 0.5};
  const an::TrueEffects t = rwtacho::cli::simulationTruth(req, res);
  ASSERT_EQ(t.size(), 3U);
  EXPECT_EQ(t[0].effect, "wobbly_disc");
  ASSERT_EQ(t[0].params.size(), 4U);
  EXPECT_EQ(t[0].params[1], (std::pair<std::string, double>{"slot1", -0.25}));
  // a count effect: its numeric parameters as given
  ASSERT_EQ(t[1].params.size(), 1U);
  EXPECT_EQ(t[1].params[0], (std::pair<std::string, double>{"p", 0.02}));
  // nonuniformity: the drawn offsets, mean (0.25) removed, and theta_e their largest magnitude
  ASSERT_EQ(t[2].params.size(), 5U);
  EXPECT_EQ(t[2].params[0], (std::pair<std::string, double>{"theta_e", 0.5}));
  EXPECT_EQ(t[2].params[2], (std::pair<std::string, double>{"d1", -0.5}));
}

TEST(TrueBesideFitted, ReportChartsThePerPulseParametersOfAnyPulsePlacingEffect) {
  const std::vector<double> d{0.3, -0.1, -0.2, 0.0};
  const an::AnalysisResult r = resultWithOffsets("wobbly_disc", d);
  // the truth, one pulse further on (the simulator's pulse 0 is the fit's pulse 1)
  an::TrueEffects truth{
      an::TrueEffect{"wobbly_disc", {{"slot0", 0.0}, {"slot1", 0.3}, {"slot2", -0.1}, {"slot3", -0.2}}}};
  const std::string page = an::htmlReport(r, "log.csv", truth);
  EXPECT_NE(page.find("Pulse offsets (wobbly_disc)"), std::string::npos);
  EXPECT_NE(page.find("The true offsets are shifted by 1 pulses"), std::string::npos);
  // the per-pulse values are in the chart, not in the table; the other parameter is
  EXPECT_EQ(page.find("<td>slot1</td>"), std::string::npos);
  EXPECT_NE(page.find("<td>amplitude</td>"), std::string::npos);
}
