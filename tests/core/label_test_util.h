// Synthetic windows for the labeling tests (labeling_test, label_fit_test,
// label_model_test), shaped like the camera's output: an 8×8 octree sample of
// a 1.4 m × 1.3 m pane, 0.1 °C quantisation, ~0.08 K noise. One generator so
// every labeling test argues about the same windows.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include "thermo/core/label_fit.h"

namespace thermo::core::fixtures {

// Central difference (f(x + h·e_k) − f(x − h·e_k)) / 2h of an objective with
// Evaluate(const double* x, double* gradient_or_null), for gradient checks.
template <typename Objective, std::size_t P>
double CentralDifference(const Objective& objective, const std::array<double, P>& x, int k,
                         double h = 1e-5) {
  std::array<double, P> plus = x, minus = x;
  plus[k] += h;
  minus[k] -= h;
  return (objective.Evaluate(plus.data(), nullptr) - objective.Evaluate(minus.data(), nullptr)) /
         (2 * h);
}

inline float Quantize(double celsius) {
  return static_cast<float>(std::round(celsius * 10.0) / 10.0);
}

// The thermal field (sim/README.md): closed = smooth, slight vertical gradient, colder frame;
// open = part of the window shows the outdoors (~6 °C) with a smooth
// transition and cold air falling along the sash; damaged = closed glazing
// with rough cold streaks running down from the top edge. Deterministic in
// `seed`.
inline LabelTrainingWindow MakeWindow(WindowLabel state, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.08);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double width = 1.4;
  const double height = 1.3;
  const double base = 17.0 + 2.0 * uniform(rng);
  const double spread = 0.3 + 0.7 * uniform(rng);
  const double opening = 0.3 + 0.3 * uniform(rng);
  std::vector<double> streaks;
  for (int s = 0; s < 3; ++s) streaks.push_back(0.15 + 1.1 * uniform(rng));
  LabelTrainingWindow window;
  window.label = state;
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double x = (i + 0.5) / 8 * width + 0.02 * (uniform(rng) - 0.5);
      const double z = (j + 0.5) / 8 * height + 0.02 * (uniform(rng) - 0.5);
      window.points.emplace_back(static_cast<float>(x), static_cast<float>(0.01 * uniform(rng)),
                                 static_cast<float>(z));
      const double edge = std::min({x, width - x, z, height - z});
      double t = base + spread * (z / height - 0.5) - (edge < 0.15 ? 0.5 * spread : 0.0);
      if (state == WindowLabel::kOpen) {
        const double mix = 1.0 / (1.0 + std::exp(-(x / width - (1.0 - opening)) / 0.15));
        t = (1.0 - mix) * (base - 2.0 * (1.0 - z / height)) + mix * (6.0 + 1.5 * z / height);
      } else if (state == WindowLabel::kDamaged) {
        for (double streak_x : streaks) {
          if (std::abs(x - streak_x) < 0.12 && z > 0.4 * height) t -= 1.0 + 3.0 * uniform(rng);
        }
      }
      window.temperature_c.push_back(Quantize(t + noise(rng)));
    }
  }
  return window;
}

// per_state windows of each state, seeds first_seed + 1000·state + s.
inline std::vector<LabelTrainingWindow> MakeSuite(std::uint64_t first_seed, int per_state) {
  std::vector<LabelTrainingWindow> windows;
  for (int s = 0; s < per_state; ++s) {
    for (WindowLabel state : {WindowLabel::kClosed, WindowLabel::kOpen, WindowLabel::kDamaged}) {
      windows.push_back(MakeWindow(state, first_seed + 1000 * static_cast<int>(state) + s));
    }
  }
  return windows;
}

}  // namespace thermo::core::fixtures
