// Per-window Sobol' statistics of the label fits (cross_entropy_fit.h).
#include "cross_entropy_fit.h"

#include "estimator_internal.h"
#include "thermo/core/energy.h"
#include "thermo/core/estimators.h"

namespace thermo::core::internal {

int FiniteWindowSamples(const LabelTrainingWindow& source, bool in_frame,
                        std::vector<Eigen::Vector3f>* points, std::vector<double>* t) {
  points->clear();
  t->clear();
  if (source.points.size() != source.temperature_c.size()) return 0;
  // The samples in the room's frame, as LabelWindow gives them to the model.
  const double factor = source.frame.sign / source.frame.scale_k;
  for (std::size_t j = 0; j < source.points.size(); ++j) {
    if (std::isfinite(source.temperature_c[j]) && source.points[j].allFinite()) {
      points->push_back(source.points[j]);
      t->push_back(in_frame ? factor * source.temperature_c[j] : source.temperature_c[j]);
    }
  }
  return static_cast<int>(t->size());
}

std::vector<SobolWindow> PrepareSobolWindows(const std::vector<LabelTrainingWindow>& windows,
                                             const SobolWindowOptions& options) {
  std::vector<SobolWindow> prepared(windows.size());
  // Each window from its own seed: the split over threads changes nothing.
  base::ParallelFor(windows.size(), 1, options.threads, [&](std::size_t begin, std::size_t end) {
    std::vector<Eigen::Vector3f> points;
    std::vector<double> t;
    for (std::size_t i = begin; i < end; ++i) {
      const int n = FiniteWindowSamples(windows[i], options.in_frame, &points, &t);
      if (n < options.k_neighbours + 1) continue;
      const NeighbourGraph graph = BuildNeighbourGraph(points, options.k_neighbours);
      const EnergyTerms terms = ComputeEnergyTerms(graph, t.data());
      if (options.require_positive_terms &&
          (!(terms.variance_sum > 0.0) || !(terms.roughness_sum > 0.0))) {
        continue;
      }
      SobolWindow& window = prepared[i];
      window.n = n;
      window.label = static_cast<int>(windows[i].label);
      window.variance_sum = terms.variance_sum;
      window.roughness_sum = terms.roughness_sum;
      window.unit_variance_sum.resize(options.fit_samples);
      window.unit_roughness_sum.resize(options.fit_samples);
      const SobolSequence sobol(n, MixSeed(options.seed, i));
      std::vector<double> u(n);
      for (int m = 0; m < options.fit_samples; ++m) {
        sobol.Point(static_cast<std::uint64_t>(m), u.data());
        const EnergyTerms unit = ComputeEnergyTerms(graph, u.data());
        window.unit_variance_sum[m] = unit.variance_sum;
        window.unit_roughness_sum[m] = unit.roughness_sum;
      }
      window.usable = true;
    }
  });
  return prepared;
}

}  // namespace thermo::core::internal
