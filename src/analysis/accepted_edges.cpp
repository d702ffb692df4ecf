// The edge filter: which pulses the model's filter (ModelSlots::edgeFilter) accepts along the trajectory.
#include "engine_impl.hpp"

namespace rwtacho::analysis {

void acceptEdges(Engine::Impl& m, const Geometry& g, const std::vector<double>& u) {
  m.acceptedBefore.clear();
  m.accepted.clear();
  if (m.slots.edgeFilter == nullptr) {
    return;
  }
  const effects::EdgeFilterContext ctx{m.nBoundaries, m.tB.data(), u.data(), m.isReset.data(), g, m.edgeCountsOnly};
  if (!m.slots.edgeFilter->accept(ctx, m.accepted, m.acceptedBefore, m.acceptedBase)) {
    m.acceptedBefore.clear();  // a trajectory the filter cannot walk: no filter model on it
    m.accepted.clear();
  }
}

}  // namespace rwtacho::analysis
