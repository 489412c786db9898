// Scenario 2's disturbance d1..d6 for the PIL image: the same expression as
// qc::sim::DisturbanceModel::paper (sim_host/src/scenario.cpp), which cannot be linked into
// the image (that file also holds the exception/std::vector code of scenarios 1-3).
// tests/pil checks on the host that the two agree bit for bit.
#pragma once
#include <array>
#include <cmath>

namespace qc::pil {

inline std::array<double, 6> paper_disturbance(double t) {
  const double slow = std::sin(0.1 * t), half = 1.5 + 1.5 * std::sin(0.5 * t);
  return {2.5 * std::sin(t), slow, slow, half, half, 1.5};
}

}  // namespace qc::pil
