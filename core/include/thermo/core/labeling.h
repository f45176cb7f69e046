// Window labeling of the paper's Section IV: Boltzmann energies E_C, E_O, E_D
// (Eq. 5a–5c, DESIGN.md §8), normalization constants Z on a box of width Δ,
// and the MAP decision with posteriors (Eq. 3, Table III).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "thermo/core/pipeline.h"

namespace thermo::core {

struct LabelingOptions {
  Variant variant = Variant::kRobust;
  int k_neighbours = 4;  // K of d(x_j, K)
  unsigned seed = 0;
  bool IsValid(std::string* error) const;
};

struct LabelingResult {
  bool ok = false;
  std::string failure;
  WindowLabel label = WindowLabel::kClosed;
  std::array<double, kNumLabels> posterior{};
  std::array<double, kNumLabels> energy{};
  std::array<double, kNumLabels> log_z{};
  double p_error = 1.0;
};

// Labels one window from its (subsampled) points and temperatures. Needs at
// least k_neighbours + 1 finite points; otherwise ok == false with a reason.
LabelingResult LabelWindow(const std::vector<Eigen::Vector3f>& points,
                           const std::vector<float>& temperature_c, const LabelingOptions& options);

}  // namespace thermo::core
