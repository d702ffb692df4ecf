// The linear trajectory: the design layout, its rows, u and the speed from theta.
#include <algorithm>
#include <cmath>

#include "engine_impl.hpp"

namespace rwtacho::analysis {

Design layout(const Engine::Impl& m) {
  Design d;
  d.nAffine = m.slots.basesSpanAffine ? 0 : (m.hasRef ? 1 : 2);
  d.nCols = d.nAffine;
  d.maxNnz = d.nAffine;
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    const auto* b = m.slots.bases[i];
    d.maxNnz += b->maxNonZero();
    if (m.slots.basisFixed[i] != 0) {
      d.basisOffset.push_back(-1);  // known coefficients: part of the constant term
      continue;
    }
    d.basisOffset.push_back(d.nCols);
    d.nCols += b->size();
  }
  return d;
}

int designRow(const Engine::Impl& m, const Design& d, const effects::BasisContext& ctx, std::size_t b, int* idx,
              double* val, double* fixedPart) {
  int k = 0;
  double fixedSum = 0.0;
  if (d.nAffine >= 1) {
    idx[k] = 0;
    val[k++] = 1.0;
  }
  if (d.nAffine >= 2) {
    idx[k] = 1;
    val[k++] = (m.tB[b] - m.tCentre) / m.tScale;
  }
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    const int n = m.slots.bases[i]->eval(ctx, b, idx + k, val + k);
    if (d.basisOffset[i] < 0) {
      const std::vector<double>* c = m.slots.coefficients[i];
      for (int j = 0; j < n; ++j) {
        const auto ci = static_cast<std::size_t>(idx[k + j]);
        fixedSum += (c != nullptr && ci < c->size()) ? val[k + j] * (*c)[ci] : 0.0;
      }
      continue;  // not a column
    }
    for (int j = 0; j < n; ++j) {
      idx[k + j] += d.basisOffset[i];
    }
    k += n;
  }
  if (fixedPart != nullptr) {
    *fixedPart = fixedSum;
  }
  return k;
}

void computeSpeed(const Engine::Impl& m, const std::vector<double>& u, std::vector<double>& speed) {
  const std::size_t B = m.nBoundaries;
  for (std::size_t b = 0; b < B; ++b) {
    std::size_t lo = b;
    std::size_t hi = b;
    if (b > 0 && m.isReset[b] == 0) {
      lo = b - 1;
    }
    if (b + 1 < B && m.isReset[b + 1] == 0) {
      hi = b + 1;
    }
    speed[b] = (hi > lo) ? (u[hi] - u[lo]) / (m.tB[hi] - m.tB[lo]) : (m.hasRef ? 0.0 : 0.0);
  }
}

// Builds u from theta (and the reference). The basis context sees the previous u as its base.
/// The terms hold their own trajectory coefficients; theta holds the free ones side by side.
/// Pull: the terms' current values into theta (missing ones 0).
void pullCoefficients(Engine::Impl& m, const Design& d) {
  for (std::size_t i = 0; i < m.slots.bases.size(); ++i) {
    if (d.basisOffset[i] < 0) {
      continue;
    }
    const std::vector<double>* c = m.slots.coefficients[i];
    for (int k = 0; k < m.slots.bases[i]->size(); ++k) {
      m.theta[static_cast<std::size_t>(d.basisOffset[i] + k)] =
          (c != nullptr && static_cast<std::size_t>(k) < c->size()) ? (*c)[static_cast<std::size_t>(k)] : 0.0;
    }
  }
}

/// Push: theta's values back to their terms.
void pushCoefficients(Engine::Impl& m, const Design& d) {
  for (std::size_t i = 0; i < m.slots.bases.size() && i < d.basisOffset.size(); ++i) {
    std::vector<double>* c = m.slots.coefficients[i];
    if (c != nullptr && d.basisOffset[i] >= 0) {
      c->assign(m.theta.begin() + d.basisOffset[i], m.theta.begin() + d.basisOffset[i] + m.slots.bases[i]->size());
    }
  }
}

void computeTrajectory(Engine::Impl& m, const Design& d, std::vector<double>& u, std::vector<double>& speed) {
  std::vector<double> prev = u;
  effects::BasisContext ctx{m.nBoundaries, m.tB.data(), prev.data(), speed.data(), m.nominalSpeed.data(), m.P, m.ts};
  for (const auto* basis : m.slots.bases) {
    basis->prepare(ctx);
  }
  std::vector<int> idx(static_cast<std::size_t>(std::max(d.maxNnz, 1)));
  std::vector<double> val(idx.size());
  for (std::size_t b = 0; b < m.nBoundaries; ++b) {
    double fixedPart = 0.0;
    const int n = designRow(m, d, ctx, b, idx.data(), val.data(), &fixedPart);
    double x = m.refBase[b] + fixedPart + m.uShift;
    for (int k = 0; k < n; ++k) {
      x += val[static_cast<std::size_t>(k)] * m.theta[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])];
    }
    u[b] = x;
  }
  computeSpeed(m, u, speed);
}

/// Everything that follows from a trajectory u: its speed, the pulses a debounce accepts, the
/// counts unwrapped against it.
void deriveFromTrajectory(Engine::Impl& m, const Observations& obs, const Geometry& g, const std::vector<double>& u,
                          std::vector<double>& speed) {
  computeSpeed(m, u, speed);
  acceptEdges(m, g, u);
  unwrapCounts(m, obs, g, u, true);
}

}  // namespace rwtacho::analysis
