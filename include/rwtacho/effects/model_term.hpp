// The analysis side of an effect (filled in with the analysis loop, issue 4).
#pragma once

namespace rwtacho::effects {
class ModelTerm {
 public:
  virtual ~ModelTerm() = default;
};
}  // namespace rwtacho::effects
