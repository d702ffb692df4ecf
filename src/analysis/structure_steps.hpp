// The steps of the structure fit (Engine::structureLoop, structure_fit.cpp), one idea each: the
// path brackets the trajectory, a squared-hinge fit of the linear parameters to the brackets, the
// pulse offsets' brackets (which the placement slot fits), and the gauge between offsets and phase.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

/// The pulse that the path's `which`-th count is: `which` itself, or with a debounce in the model
/// the `which`-th accepted edge (past the last accepted edge: as if every pulse were accepted).
std::int64_t pulseOfCount(const Engine::Impl& m, std::int64_t which);

/// The bracket of each boundary from the most likely path: pos(a) <= u_b < pos(a + 1), a = the
/// pulse of the path's count A_b and of the next count (pulseOfCount()).
void pathBrackets(const Engine::Impl& m, const Geometry& g, std::vector<double>& lo, std::vector<double>& hi);

/// The design of the linear trajectory evaluated once (CSR rows) and its column scales (the
/// largest |value| of each column, 1 for an empty one).
struct DesignRows {
  std::vector<std::size_t> rowStart;  ///< row b holds entries rowStart[b] .. rowStart[b + 1] - 1
  std::vector<int> colIdx;
  std::vector<double> colVal;
  std::vector<double> colScaled;  ///< colVal in scaled parameters (colVal / scale of its column)
  std::vector<double> rowFixed;   ///< the fixed bases' part of u_b
  std::vector<double> scale;
};
DesignRows evaluateDesign(const Engine::Impl& m, const Design& d, const effects::BasisContext& ctx);

/// One row of the hinge fit: where u_b sits against its bracket [lo, hi) with a margin inside.
struct HingeRow {
  char active = 0;      ///< 1: u_b is outside the bracket shrunk by the margin (a violated hinge)
  double target = 0.0;  ///< the point the row pulls u_b to (the nearest margin, or the middle)
  double weight = 1.0;  ///< the hinge's weight (robust: small for a row far outside)
};
/// Coarse phase: margin kInsideMargin, Huber weights; fine phase: a hair's margin, the gross
/// violations left out (weight 0). The margin is at most a quarter of the bracket.
HingeRow hingeRow(double ub, double lo, double hi, bool finePhase);

/// The squared-hinge least-squares fit of theta to the brackets (coarse, then fine), u from theta.
/// `start` is the trajectory the design was evaluated on. Returns false when the fit diverged (u
/// is then `start` again).
bool hingeFit(Engine::Impl& m, const Design& d, const DesignRows& rows, const std::vector<double>& lo,
              const std::vector<double>& hi, const std::vector<double>& start, std::vector<double>& u);

/// Each pulse's brackets from the path and the trajectory u, what the model's placement
/// (ModelSlots::placement) fits the offsets to: pulse a of count A_b (pulseOfCount()) gives
/// d_(a mod P) <= u_b - a, the next one a' gives d_(a' mod P) > u_b - a'.
effects::OffsetBrackets pulseBrackets(const Engine::Impl& m, const std::vector<double>& u);

/// The gauge: a common shift of every offset is a shift of the wheel's phase, so the offsets'
/// mean goes to zero and the trajectory (and uShift) moves with it; pos(j) - u is unchanged.
void centreOffsets(std::vector<double>& offsets, double& uShift, std::vector<double>& u);

/// How many boundaries changed their pulse index between two paths (all, if their sizes differ).
std::size_t pathChanges(const std::vector<std::int64_t>& before, const std::vector<std::int64_t>& after);

}  // namespace rwtacho::analysis
