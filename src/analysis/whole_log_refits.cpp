// Which screened candidates are refitted on the whole log, and which together (whole_log_refits.hpp).
#include "whole_log_refits.hpp"

#include <algorithm>

namespace rwtacho::analysis {

bool runnerUpInReach(double bestScreened, double bestRefitted, double runnerUp, double margin) {
  return runnerUp > 0.0 && !(std::min(bestScreened, bestRefitted) - runnerUp > margin);
}

WholeLogRefits planWholeLogRefits(const std::vector<double>& eligible, double margin) {
  WholeLogRefits plan;
  if (eligible.empty() || !(eligible[0] > 0.0)) {
    return plan;
  }
  plan.together.push_back(0);
  if (eligible.size() < 2 || !(eligible[1] > 0.0)) {
    return plan;
  }
  // min(screened, refitted) <= screened: within reach of the screened figure is within reach of both
  if (runnerUpInReach(eligible[0], eligible[0], eligible[1], margin)) {
    plan.together.push_back(1);
  } else {
    plan.runnerUpAfter = true;
  }
  return plan;
}

}  // namespace rwtacho::analysis
