// Fitting the normalised-statistics labeling model (label_model.h,
// label_fit.h): minimum mean cross-entropy of the MAP posteriors (Eq. 2–4 with
// equal priors) over labelled windows, log Z_L on the box recomputed for every
// parameter vector from per-window Sobol' statistics, Ceres L-BFGS with an
// analytic gradient.
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cross_entropy_fit.h"
#include "thermo/core/label_fit.h"

namespace thermo::core {
namespace {

constexpr int kP = LogStatFitObjective::kNumParams;
constexpr int kBox = LogStatFitObjective::kLogBoxWidth;
constexpr double kMinWidth = 0.05;

// Student-t energy (label_model.h) of features (a, b) for label parameters
// p = (m, log s, c, log w) and its derivatives: d_params[0..4) by p, d_a and
// d_b by a and b. With ψ(z) = z / (1 + z²/ν) = dE/dz.
double EnergyAndDerivatives(const double* p, double nu, double a, double b, double* d_params,
                            double* d_a, double* d_b) {
  const double inv_s = std::exp(-p[1]);
  const double inv_w = std::exp(-p[3]);
  const double za = (a - p[0]) * inv_s;
  const double zb = (b - p[2]) * inv_w;
  if (d_params != nullptr) {
    const double psi_a = za / (1.0 + za * za / nu);
    const double psi_b = zb / (1.0 + zb * zb / nu);
    d_params[0] = -psi_a * inv_s;
    d_params[1] = -psi_a * za;
    d_params[2] = -psi_b * inv_w;
    d_params[3] = -psi_b * zb;
    *d_a = psi_a * inv_s;
    *d_b = psi_b * inv_w;
  }
  return 0.5 * nu * (std::log1p(za * za / nu) + std::log1p(zb * zb / nu));
}

// One Student-t component of the context factors (label_model.h) of a
// window's features `context` (NaN = unknown, left out, as are the features
// outside `mask`): s = Σ_k (−E_k − log Z_k) with log Z_k = log s_k + const,
// the mean and log width of feature k at x[index_of(k)], x[index_of(k) + 1];
// ds/dθ into *d when d is not null. Returns s.
template <class IndexOf>
double ContextComponent(const std::array<double, kNumContextFeatures>& context, const double* x,
                        double nu, unsigned mask, IndexOf index_of, std::array<double, kP>* d) {
  const double log_kernel = 0.5 * std::log(nu * 3.14159265358979323846) +
                            std::lgamma(0.5 * (nu - 1.0)) - std::lgamma(0.5 * nu);
  double s = 0.0;
  for (int k = 0; k < kNumContextFeatures; ++k) {
    const double f = context[k];
    if (!std::isfinite(f) || !((mask >> k) & 1u)) continue;
    const int i = index_of(k);
    const double inv_s = std::exp(-x[i + 1]);
    const double z = (f - x[i]) * inv_s;
    s -= 0.5 * nu * std::log1p(z * z / nu) + x[i + 1] + log_kernel;
    if (d != nullptr) {
      const double psi = z / (1.0 + z * z / nu);
      (*d)[i] = psi * inv_s;
      (*d)[i + 1] = psi * z - 1.0;
    }
  }
  return s;
}

// Adds the context factors of `label` to its score (and their gradient to
// *d_score when not null): one component, or for the open label with
// `open_mixture` log((1 − π)e^{s1} + π e^{s2}), π = 1/(1 + e^{−y}), each
// component's gradient weighted by its responsibility r_c, d/dy = r2 − π.
void AddContextScore(const std::array<double, kNumContextFeatures>& context, const double* x,
                     int label, double nu, unsigned mask, bool open_mixture, double* score,
                     std::array<double, kP>* d_score) {
  const auto first_index = [label](int k) { return LogStatFitObjective::ContextIndex(label, k); };
  if (!open_mixture || label != static_cast<int>(WindowLabel::kOpen)) {
    *score += ContextComponent(context, x, nu, mask, first_index, d_score);
    return;
  }
  std::array<double, kP> d1{}, d2{};
  const bool gradient = d_score != nullptr;
  const double s1 = ContextComponent(context, x, nu, mask, first_index, gradient ? &d1 : nullptr);
  const double s2 = ContextComponent(
      context, x, nu, mask, [](int k) { return LogStatFitObjective::SecondIndex(k); },
      gradient ? &d2 : nullptr);
  const double y = x[LogStatFitObjective::kLogitSecondWeight];
  const double pi = 1.0 / (1.0 + std::exp(-y));
  // log(1 − π) = −log(1 + e^y), log π = −log(1 + e^{−y}), computed stably.
  const auto softplus = [](double v) {
    return v > 0 ? v + std::log1p(std::exp(-v)) : std::log1p(std::exp(v));
  };
  const double l1 = -softplus(y) + s1, l2 = -softplus(-y) + s2;
  const double top = std::max(l1, l2);
  const double e1 = std::exp(l1 - top), e2 = std::exp(l2 - top);
  *score += top + std::log(e1 + e2);
  if (gradient) {
    const double r1 = e1 / (e1 + e2), r2 = e2 / (e1 + e2);
    for (int k = 0; k < kP; ++k) (*d_score)[k] += r1 * d1[k] + r2 * d2[k];
    (*d_score)[LogStatFitObjective::kLogitSecondWeight] = r2 - pi;
  }
}

}  // namespace

bool LogStatFitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (k_neighbours < 1) return fail("label model fit k_neighbours must be >= 1");
  if (fit_samples < 16) return fail("label model fit fit_samples must be >= 16");
  if (max_iterations < 1) return fail("label model fit max_iterations must be >= 1");
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight)) {
    return fail("label model fit prior_weight must be finite and >= 0");
  }
  if (threads < 1) return fail("label model fit threads must be >= 1");
  std::string why;
  if (!initial.IsValid(&why)) return fail("label model fit initial: " + why);
  if (fit_open_mixture && !fit_context) {
    return fail("label model fit: fit_open_mixture needs fit_context");
  }
  if (fit_context && !(initial.tail_dof > 1.0)) {
    return fail("label model fit: fit_context needs initial.tail_dof (ν) > 1");
  }
  return true;
}

LogStatModel MomentStartModel(const std::vector<LabelTrainingWindow>& windows, int k_neighbours,
                              const LogStatModel& base) {
  LogStatModel model = base;
  std::array<double, kNumLabels> count{}, sum_a{}, sum_b{}, sum_aa{}, sum_bb{};
  std::array<std::array<double, kNumContextFeatures>, kNumLabels> context_count{}, context_sum{},
      context_sum2{};
  std::vector<Eigen::Vector3f> points;
  std::vector<double> t;
  for (const LabelTrainingWindow& window : windows) {
    const int n = internal::FiniteWindowSamples(window, true, &points, &t);
    if (n < k_neighbours + 1) continue;
    const NeighbourGraph graph = BuildNeighbourGraph(points, k_neighbours);
    const LogStatFeatures f = ComputeLogStatFeatures(ComputeEnergyTerms(graph, t.data()), n, base);
    const int label = static_cast<int>(window.label);
    count[label] += 1.0;
    sum_a[label] += f.log_variance;
    sum_b[label] += f.log_ratio;
    sum_aa[label] += f.log_variance * f.log_variance;
    sum_bb[label] += f.log_ratio * f.log_ratio;
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const double value = window.context[k];
      if (!std::isfinite(value)) continue;
      context_count[label][k] += 1.0;
      context_sum[label][k] += value;
      context_sum2[label][k] += value * value;
    }
  }
  for (int label = 0; label < kNumLabels; ++label) {
    if (count[label] < 2.0) continue;  // keep base's parameters for a label without data
    LogStatParams& p = model.labels[label];
    p.var_mean = sum_a[label] / count[label];
    p.ratio_mean = sum_b[label] / count[label];
    p.var_width =
        std::max(kMinWidth,
                 std::sqrt(std::max(0.0, sum_aa[label] / count[label] - p.var_mean * p.var_mean)));
    p.ratio_width = std::max(kMinWidth, std::sqrt(std::max(0.0, sum_bb[label] / count[label] -
                                                                    p.ratio_mean * p.ratio_mean)));
  }
  for (int label = 0; label < kNumLabels; ++label) {
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const double c = context_count[label][k];
      if (c < 2.0) continue;  // keep base's parameters
      ContextParams& p = model.context[label][k];
      p.mean = context_sum[label][k] / c;
      p.width = std::max(kMinWidth,
                         std::sqrt(std::max(0.0, context_sum2[label][k] / c - p.mean * p.mean)));
    }
  }
  if (base.open_mixture) {
    // The open windows split by the sign of vertical_tilt: the first component
    // from tilt >= 0 (casement), the second from tilt < 0 (tilted sash).
    std::array<std::array<double, kNumContextFeatures>, 2> n{}, sum{}, sum2{};
    std::array<double, 2> members{};
    for (const LabelTrainingWindow& window : windows) {
      const double tilt = window.context[kVerticalTilt];
      if (window.label != WindowLabel::kOpen || !std::isfinite(tilt)) continue;
      const int part = tilt < 0.0 ? 1 : 0;
      members[part] += 1.0;
      for (int k = 0; k < kNumContextFeatures; ++k) {
        const double value = window.context[k];
        if (!std::isfinite(value)) continue;
        n[part][k] += 1.0;
        sum[part][k] += value;
        sum2[part][k] += value * value;
      }
    }
    if (members[0] >= 2.0 && members[1] >= 2.0) {
      for (int part = 0; part < 2; ++part) {
        for (int k = 0; k < kNumContextFeatures; ++k) {
          if (n[part][k] < 2.0) continue;
          ContextParams& p = part == 0 ? model.context[static_cast<int>(WindowLabel::kOpen)][k]
                                       : model.open_second[k];
          p.mean = sum[part][k] / n[part][k];
          p.width = std::max(
              kMinWidth, std::sqrt(std::max(0.0, sum2[part][k] / n[part][k] - p.mean * p.mean)));
        }
      }
      model.open_second_weight = members[1] / (members[0] + members[1]);
    } else {
      model.open_second = model.context[static_cast<int>(WindowLabel::kOpen)];
    }
  }
  return model;
}

std::array<double, kP> LogStatFitObjective::ToVector(const LogStatModel& model) {
  std::array<double, kP> x{};
  for (int label = 0; label < kNumLabels; ++label) {
    const LogStatParams& p = model.labels[label];
    x[4 * label + 0] = p.var_mean;
    x[4 * label + 1] = std::log(p.var_width);
    x[4 * label + 2] = p.ratio_mean;
    x[4 * label + 3] = std::log(p.ratio_width);
  }
  x[kBox] = std::log(model.box_width);
  for (int label = 0; label < kNumLabels; ++label) {
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const int i = LogStatFitObjective::ContextIndex(label, k);
      x[i] = model.context[label][k].mean;
      x[i + 1] = std::log(model.context[label][k].width);
    }
  }
  for (int k = 0; k < kNumContextFeatures; ++k) {
    const int i = LogStatFitObjective::SecondIndex(k);
    x[i] = model.open_second[k].mean;
    x[i + 1] = std::log(model.open_second[k].width);
  }
  const double weight = std::clamp(model.open_second_weight, 1e-6, 1.0 - 1e-6);
  x[LogStatFitObjective::kLogitSecondWeight] = std::log(weight / (1.0 - weight));
  return x;
}

LogStatModel LogStatFitObjective::FromVector(const double* x, const LogStatModel& base) {
  LogStatModel model = base;
  for (int label = 0; label < kNumLabels; ++label) {
    model.labels[label] = LogStatParams{x[4 * label + 0], std::exp(x[4 * label + 1]),
                                        x[4 * label + 2], std::exp(x[4 * label + 3])};
  }
  model.box_width = std::exp(x[kBox]);
  for (int label = 0; label < kNumLabels; ++label) {
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const int i = LogStatFitObjective::ContextIndex(label, k);
      model.context[label][k] = ContextParams{x[i], std::exp(x[i + 1])};
    }
  }
  for (int k = 0; k < kNumContextFeatures; ++k) {
    const int i = LogStatFitObjective::SecondIndex(k);
    model.open_second[k] = ContextParams{x[i], std::exp(x[i + 1])};
  }
  model.open_second_weight = 1.0 / (1.0 + std::exp(-x[LogStatFitObjective::kLogitSecondWeight]));
  return model;
}

LogStatFitObjective::LogStatFitObjective(const std::vector<LabelTrainingWindow>& windows,
                                         const LogStatFitOptions& options)
    : variance_floor_(options.initial.variance_floor_k2),
      roughness_floor_(options.initial.roughness_floor_k),
      nu_(options.initial.tail_dof),
      use_context_(options.fit_context),
      open_mixture_(options.fit_context && options.fit_open_mixture),
      context_mask_(options.initial.context_mask),
      threads_(options.threads) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  internal::SobolWindowOptions prepare;
  prepare.k_neighbours = options.k_neighbours;
  prepare.fit_samples = options.fit_samples;
  prepare.seed = options.seed;
  prepare.in_frame = true;
  prepare.threads = threads_;
  std::vector<internal::SobolWindow> prepared = internal::PrepareSobolWindows(windows, prepare);
  for (std::size_t i = 0; i < prepared.size(); ++i) {
    internal::SobolWindow& source = prepared[i];
    if (!source.usable) {
      ++skipped_;
      continue;
    }
    // The statistics per point: S2/n and R/n.
    const int n = source.n;
    Window window;
    window.n = n;
    window.label = source.label;
    window.context = windows[i].context;
    window.variance = source.variance_sum / n;
    window.roughness = source.roughness_sum / n;
    window.unit_variance = std::move(source.unit_variance_sum);
    window.unit_roughness = std::move(source.unit_roughness_sum);
    for (double& value : window.unit_variance) value /= n;
    for (double& value : window.unit_roughness) value /= n;
    windows_.push_back(std::move(window));
  }
}

double LogStatFitObjective::WindowLoss(const Window& window, const double* x, double* gradient,
                                       std::array<double, kNumLabels>* log_posterior) const {
  const double box = std::exp(x[kBox]);
  const double box2 = box * box;
  const int samples = static_cast<int>(window.unit_variance.size());
  std::array<double, kNumLabels> score{};
  std::array<std::array<double, kP>, kNumLabels> d_score{};
  std::vector<double> log_w(samples);
  const double a_data = std::log(window.variance + variance_floor_);
  const double b_data = std::log(window.roughness + roughness_floor_) - 0.5 * a_data;
  for (int label = 0; label < kNumLabels; ++label) {
    const double* p = x + 4 * label;
    double d_data[4] = {0, 0, 0, 0};
    double unused_a = 0.0, unused_b = 0.0;
    const double energy = EnergyAndDerivatives(p, nu_, a_data, b_data, gradient ? d_data : nullptr,
                                               &unused_a, &unused_b);
    double max_log_w = -std::numeric_limits<double>::infinity();
    for (int m = 0; m < samples; ++m) {
      const double a = std::log(box2 * window.unit_variance[m] + variance_floor_);
      const double b = std::log(box * window.unit_roughness[m] + roughness_floor_) - 0.5 * a;
      log_w[m] = -EnergyAndDerivatives(p, nu_, a, b, nullptr, nullptr, nullptr);
      max_log_w = std::max(max_log_w, log_w[m]);
    }
    double sum_w = 0.0;
    double mean_d[4] = {0, 0, 0, 0};
    double mean_box = 0.0;
    for (int m = 0; m < samples; ++m) {
      const double w = std::exp(log_w[m] - max_log_w);
      sum_w += w;
      if (gradient != nullptr) {
        const double v = box2 * window.unit_variance[m];
        const double r = box * window.unit_roughness[m];
        const double a = std::log(v + variance_floor_);
        const double b = std::log(r + roughness_floor_) - 0.5 * a;
        double d[4], d_a = 0.0, d_b = 0.0;
        EnergyAndDerivatives(p, nu_, a, b, d, &d_a, &d_b);
        for (int k = 0; k < 4; ++k) mean_d[k] += w * d[k];
        // a = log(Δ²v + v0), b = log(Δr + r0) − a/2.
        const double da = 2.0 * v / (v + variance_floor_);
        const double db = r / (r + roughness_floor_) - 0.5 * da;
        mean_box += w * (d_a * da + d_b * db);
      }
    }
    const double log_z = max_log_w + std::log(sum_w / samples);
    score[label] = -energy - log_z;
    if (gradient != nullptr) {
      // d(−log Z)/dθ = E_w[dE/dθ].
      for (int k = 0; k < 4; ++k) d_score[label][4 * label + k] = -d_data[k] + mean_d[k] / sum_w;
      d_score[label][kBox] = mean_box / sum_w;
    }
    if (use_context_) {
      AddContextScore(window.context, x, label, nu_, context_mask_, open_mixture_, &score[label],
                      gradient != nullptr ? &d_score[label] : nullptr);
    }
  }
  return internal::CrossEntropy(score, d_score, window.label, gradient, log_posterior);
}

double LogStatFitObjective::Evaluate(const double* x, double* gradient) const {
  return internal::MeanWindowLoss<kP>(
      windows_.size(), threads_,
      [&](std::size_t i, double* g) { return WindowLoss(windows_[i], x, g, nullptr); }, gradient);
}

std::array<double, kNumLabels> LogStatFitObjective::LogPosterior(int i, const double* x) const {
  std::array<double, kNumLabels> log_posterior{};
  WindowLoss(windows_.at(static_cast<std::size_t>(i)), x, nullptr, &log_posterior);
  return log_posterior;
}

LogStatFitResult FitLogStatModel(const std::vector<LabelTrainingWindow>& windows,
                                 const LogStatFitOptions& options) {
  LogStatFitResult result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.failure = error;
    return result;
  }
  try {
    LogStatFitOptions used = options;
    used.initial.use_context = options.fit_context;
    used.initial.open_mixture = options.fit_context && options.fit_open_mixture;
    if (options.moment_start) {
      used.initial = MomentStartModel(windows, options.k_neighbours, used.initial);
    }
    result.start = used.initial;
    const LogStatFitObjective objective(windows, used);
    result.windows_used = objective.used();
    result.windows_skipped = objective.skipped();
    if (objective.used() == 0) {
      result.failure = "label model fit has no usable training window (" +
                       std::to_string(windows.size()) +
                       " given; each needs >= k_neighbours + 1 finite points)";
      return result;
    }
    const std::array<double, kP> x0 = LogStatFitObjective::ToVector(used.initial);
    std::vector<int> free;
    for (int k = 0; k < kBox; ++k) free.push_back(k);
    if (options.fit_box_width) free.push_back(kBox);
    if (options.fit_context) {
      for (int label = 0; label < kNumLabels; ++label) {
        for (int k = 0; k < kNumContextFeatures; ++k) {
          if (!((options.initial.context_mask >> k) & 1u)) continue;
          free.push_back(LogStatFitObjective::ContextIndex(label, k));
          free.push_back(LogStatFitObjective::ContextIndex(label, k) + 1);
        }
      }
      if (options.fit_open_mixture) {
        for (int k = 0; k < kNumContextFeatures; ++k) {
          if (!((options.initial.context_mask >> k) & 1u)) continue;
          free.push_back(LogStatFitObjective::SecondIndex(k));
          free.push_back(LogStatFitObjective::SecondIndex(k) + 1);
        }
        free.push_back(LogStatFitObjective::kLogitSecondWeight);
      }
    }
    result.initial_log_loss = objective.Evaluate(x0.data(), nullptr);
    const internal::CrossEntropyMinimum<kP> minimum = internal::MinimizeCrossEntropy(
        objective, x0, free, options.prior_weight, options.max_iterations);
    const std::array<double, kP>& x = minimum.x;
    result.solver_report = minimum.report;
    result.iterations = minimum.iterations;
    if (!minimum.usable) {
      result.failure = "label model fit: Ceres found no usable solution: " + result.solver_report;
      return result;
    }
    result.final_log_loss = objective.Evaluate(x.data(), nullptr);
    result.model = LogStatFitObjective::FromVector(x.data(), used.initial);
    result.ok = true;
  } catch (const std::exception& exception) {
    result.failure = std::string("label model fit failed: ") + exception.what();
  }
  return result;
}

}  // namespace thermo::core
