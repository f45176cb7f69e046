// The cross-entropy fitting driver shared by both label fits (label_fit.h:
// LabelFitObjective for the α's of Eq. 5a–5c, LogStatFitObjective for the
// normalised-statistics model): the per-window Sobol' statistics on the unit
// box, the softmax cross-entropy of a window's per-label scores, the mean over
// windows with a reduction in window order, and the Ceres L-BFGS minimisation
// over a subset of the parameters with a Gaussian prior around the start.
// The energy (how a label's score and its gradient follow from the
// parameters) is the caller's; everything else is here.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "thermo/base/parallel.h"
#include "thermo/core/label_fit.h"

namespace thermo::core::internal {

// The finite samples of a window: points with a finite position and
// temperature, the temperature divided into the room's frame
// (frame.sign / frame.scale_k) when in_frame. Returns their number (0 when
// points and temperatures differ in length).
int FiniteWindowSamples(const LabelTrainingWindow& source, bool in_frame,
                        std::vector<Eigen::Vector3f>* points, std::vector<double>* t);

// Statistics of one training window for a fit: S2 and R of its temperatures
// and of M randomized Sobol' points u_m on the unit box (the window's own kNN
// graph, scramble MixSeed(seed, window index)).
struct SobolWindow {
  bool usable = false;  // enough finite points (and positive S2, R when required)
  int n = 0;
  int label = 0;
  double variance_sum = 0.0;
  double roughness_sum = 0.0;
  std::vector<double> unit_variance_sum;   // S2(u_m)
  std::vector<double> unit_roughness_sum;  // R(u_m)
};

struct SobolWindowOptions {
  int k_neighbours = 4;
  int fit_samples = 1024;
  std::uint64_t seed = 0;
  bool in_frame = false;                // temperatures in the room's frame (FiniteWindowSamples)
  bool require_positive_terms = false;  // S2 = 0 or R = 0 makes a window unusable
  int threads = 1;                      // results do not depend on it
};

// One entry per input window, in input order; unusable windows have
// usable == false and no statistics.
std::vector<SobolWindow> PrepareSobolWindows(const std::vector<LabelTrainingWindow>& windows,
                                             const SobolWindowOptions& options);

// Cross-entropy −log P(label) of per-label scores s_L (log posterior up to a
// constant), its gradient added to gradient[0..N) from the scores' gradient
// rows d_score[L] (when gradient is non-null), and the log posteriors
// (when log_posterior is non-null).
template <std::size_t N>
double CrossEntropy(const std::array<double, kNumLabels>& score,
                    const std::array<std::array<double, N>, kNumLabels>& d_score, int label,
                    double* gradient, std::array<double, kNumLabels>* log_posterior) {
  const double max_score = *std::max_element(score.begin(), score.end());
  double total = 0.0;
  for (double s : score) total += std::exp(s - max_score);
  const double log_total = max_score + std::log(total);
  if (log_posterior != nullptr) {
    for (int l = 0; l < kNumLabels; ++l) (*log_posterior)[l] = score[l] - log_total;
  }
  if (gradient != nullptr) {
    for (int l = 0; l < kNumLabels; ++l) {
      const double coefficient = std::exp(score[l] - log_total) - (l == label ? 1.0 : 0.0);
      for (std::size_t k = 0; k < N; ++k) gradient[k] += coefficient * d_score[l][k];
    }
  }
  return log_total - score[label];
}

// Windows per chunk of the parallel objective (any value gives the same result).
constexpr std::size_t kFitWindowChunk = 4;

// (1/count)·Σ_i window_loss(i, g_i) and, when gradient is non-null, the mean
// of the per-window gradients g_i (each zeroed before its call) into
// gradient[0..N). Windows run in parallel; the sums run in window order, so
// the result is the same for any thread count. NaN for count == 0.
template <std::size_t N, typename WindowLoss>
double MeanWindowLoss(std::size_t count, int threads, const WindowLoss& window_loss,
                      double* gradient) {
  if (count == 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> loss(count, 0.0);
  std::vector<std::array<double, N>> grad(count);
  base::ParallelFor(count, kFitWindowChunk, threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      grad[i].fill(0.0);
      loss[i] = window_loss(i, gradient != nullptr ? grad[i].data() : nullptr);
    }
  });
  double total = 0.0;
  if (gradient != nullptr) std::fill(gradient, gradient + N, 0.0);
  for (std::size_t i = 0; i < count; ++i) {
    total += loss[i];
    if (gradient != nullptr) {
      for (std::size_t k = 0; k < N; ++k) gradient[k] += grad[i][k];
    }
  }
  const double scale = 1.0 / static_cast<double>(count);
  if (gradient != nullptr) {
    for (std::size_t k = 0; k < N; ++k) gradient[k] *= scale;
  }
  return total * scale;
}

// The outcome of MinimizeCrossEntropy: the full parameter vector (the fixed
// entries at x0), Ceres' brief report and iteration count.
template <std::size_t N>
struct CrossEntropyMinimum {
  bool usable = false;  // Ceres' solution is usable and its cost finite
  std::array<double, N> x{};
  std::string report;
  int iterations = 0;
};

// Minimises objective.Evaluate(x, gradient) (the mean cross-entropy) plus
// prior_weight/2·‖x_free − x0_free‖² over the entries `free` of x with Ceres'
// L-BFGS; the other entries stay at x0.
template <std::size_t N, typename Objective>
CrossEntropyMinimum<N> MinimizeCrossEntropy(const Objective& objective,
                                            const std::array<double, N>& x0,
                                            const std::vector<int>& free, double prior_weight,
                                            int max_iterations) {
  class Function final : public ceres::FirstOrderFunction {
   public:
    Function(const Objective* objective, const std::array<double, N>& x0,
             const std::vector<int>& free, double prior_weight)
        : objective_(objective), x0_(x0), free_(free), prior_weight_(prior_weight) {}
    int NumParameters() const override { return static_cast<int>(free_.size()); }
    bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
      std::array<double, N> x = x0_;
      for (std::size_t k = 0; k < free_.size(); ++k) x[free_[k]] = parameters[k];
      std::array<double, N> full_gradient{};
      *cost = objective_->Evaluate(x.data(), gradient != nullptr ? full_gradient.data() : nullptr);
      for (std::size_t k = 0; k < free_.size(); ++k) {
        const double d = parameters[k] - x0_[free_[k]];
        *cost += 0.5 * prior_weight_ * d * d;
        if (gradient != nullptr) gradient[k] = full_gradient[free_[k]] + prior_weight_ * d;
      }
      return std::isfinite(*cost);
    }

   private:
    const Objective* objective_;
    std::array<double, N> x0_;
    std::vector<int> free_;
    double prior_weight_;
  };
  std::vector<double> parameters;
  for (int k : free) parameters.push_back(x0[k]);
  ceres::GradientProblem problem(new Function(&objective, x0, free, prior_weight));
  ceres::GradientProblemSolver::Options solver;
  solver.line_search_direction_type = ceres::LBFGS;
  solver.max_num_iterations = max_iterations;
  solver.function_tolerance = 1e-10;
  solver.gradient_tolerance = 1e-9;
  solver.parameter_tolerance = 1e-10;
  solver.logging_type = ceres::SILENT;
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver, problem, parameters.data(), &summary);
  CrossEntropyMinimum<N> minimum;
  minimum.x = x0;
  for (std::size_t k = 0; k < free.size(); ++k) minimum.x[free[k]] = parameters[k];
  minimum.report = summary.BriefReport();
  minimum.iterations = static_cast<int>(summary.iterations.size());
  minimum.usable = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  return minimum;
}

}  // namespace thermo::core::internal
