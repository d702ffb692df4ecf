#include "term_slots.hpp"

namespace rwtacho::analysis {

bool placesPulses(const effects::ModelTerm& t) {
  auto c = t.clone();
  effects::ModelSlots s;
  c->contribute(s);
  return s.placement != nullptr || s.fixedOffsets != nullptr;
}

ClaimKind claimKind(const effects::ModelTerm& t) {
  auto c = t.clone();
  effects::ModelSlots s;
  c->contribute(s);
  ClaimKind k;
  for (const auto* ch : s.slips) {
    k.slips = k.slips || ch->scope() == effects::SlipScope::Count;
  }
  k.jitter = s.coherentJitterSec > 0.0 || s.edgeJitterSec > 0.0;
  return k;
}

}  // namespace rwtacho::analysis
