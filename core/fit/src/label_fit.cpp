// Fitting the labeling's α's and box width Δ by minimum cross-entropy of the
// MAP posteriors (Eq. 2–4 with equal priors) over labelled windows, with
// Ceres' L-BFGS and an analytic gradient; see label_fit.h for why log Z can be
// recomputed exactly-for-structure from per-window Sobol' statistics.
#include "thermo/core/label_fit.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cross_entropy_fit.h"

namespace thermo::core {
namespace {

constexpr int kC = static_cast<int>(WindowLabel::kClosed);
constexpr int kO = static_cast<int>(WindowLabel::kOpen);
constexpr int kD = static_cast<int>(WindowLabel::kDamaged);
constexpr int kLogBox = LabelFitObjective::kLogBoxWidth;  // index of log Δ in x
constexpr int kN = LabelFitObjective::kNumParams;

// Up to three energy terms of one label: value_k = α_k·φ_k; box_power_k is the
// power of Δ that φ_k picks up on the box (S2 ∝ Δ², R ∝ Δ); param_k the index
// of log α_k in the parameter vector.
struct LabelTerms {
  int count = 0;
  std::array<double, 3> value{};
  std::array<int, 3> box_power{};
  std::array<int, 3> param{};
};

// The terms of E_L for statistics (S2, R) of n points (Eq. 5a–5c; damaged
// with the closed-like terms when `extended`, labeling.h DamagedEnergyForm);
// alpha[k] = exp(x[k]).
LabelTerms TermsFor(int label, const double* alpha, double s2, double r, int n, bool extended) {
  LabelTerms terms;
  const double nd = static_cast<double>(n);
  if (label == kC) {
    terms.count = 2;
    terms.value = {alpha[0] * s2 / nd, alpha[1] * r / nd};
    terms.box_power = {2, 1};
    terms.param = {0, 1};
  } else if (label == kO) {
    terms.count = 2;
    terms.value = {alpha[2] * nd / s2, alpha[3] * r / nd};
    terms.box_power = {-2, 1};
    terms.param = {2, 3};
  } else if (extended) {
    terms.count = 3;
    terms.value = {alpha[4] * nd / r, alpha[5] * s2 / nd, alpha[6] * r / nd};
    terms.box_power = {-1, 2, 1};
    terms.param = {4, 5, 6};
  } else {
    terms.count = 1;
    terms.value = {alpha[4] * nd / r, 0.0, 0.0};
    terms.box_power = {-1, 0, 0};
    terms.param = {4, 0, 0};
  }
  return terms;
}

}  // namespace

bool LabelFitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (k_neighbours < 1) return fail("label fit k_neighbours must be >= 1");
  if (fit_samples < 16) return fail("label fit fit_samples must be >= 16");
  if (max_iterations < 1) return fail("label fit max_iterations must be >= 1");
  if (!(prior_weight >= 0.0) || !std::isfinite(prior_weight)) {
    return fail("label fit prior_weight must be finite and >= 0");
  }
  if (threads < 1) return fail("label fit threads must be >= 1");
  if (!(initial.box_width > 0.0) || !std::isfinite(initial.box_width)) {
    return fail("label fit initial.box_width (Δ, kelvin) must be finite and > 0");
  }
  const bool extended = damaged_energy == DamagedEnergyForm::kWithClosedTerms;
  const double weights[7] = {initial.params[kC].a_var,   initial.params[kC].a_smooth,
                             initial.params[kO].a_var,   initial.params[kO].a_smooth,
                             initial.params[kD].a_rough, initial.params[kD].a_var,
                             initial.params[kD].a_smooth};
  for (int k = 0; k < (extended ? 7 : 5); ++k) {
    if (!(weights[k] > 0.0) || !std::isfinite(weights[k])) {
      return fail(std::string("label fit initial weights (closed a_var, a_smooth; open a_var, "
                              "a_smooth; damaged a_rough") +
                  (extended ? ", a_var, a_smooth" : "") +
                  ") must all be finite and > 0 (the fit works on log α)");
    }
  }
  if (initial.damaged_energy != damaged_energy) {
    return fail("label fit initial.damaged_energy must equal damaged_energy");
  }
  for (const EnergyParams& params : initial.params) {
    if (!(params.temperature > 0.0) || !std::isfinite(params.temperature)) {
      return fail("label fit initial temperatures must be finite and > 0");
    }
  }
  return true;
}

std::array<double, LabelFitObjective::kNumParams> LabelFitObjective::ToVector(
    const FittedLabelParams& fitted) {
  // Only α/T matters, so the temperatures are folded into the weights.
  // Weights that are 0 (the damaged a_var, a_smooth of Table II) map to 0: they
  // are unused by the kTableTwo form.
  const auto& p = fitted.params;
  auto log_ratio = [](double weight, double temperature) {
    return weight > 0.0 ? std::log(weight / temperature) : 0.0;
  };
  return {
      log_ratio(p[kC].a_var, p[kC].temperature),    log_ratio(p[kC].a_smooth, p[kC].temperature),
      log_ratio(p[kO].a_var, p[kO].temperature),    log_ratio(p[kO].a_smooth, p[kO].temperature),
      log_ratio(p[kD].a_rough, p[kD].temperature),  log_ratio(p[kD].a_var, p[kD].temperature),
      log_ratio(p[kD].a_smooth, p[kD].temperature), std::log(fitted.box_width)};
}

FittedLabelParams LabelFitObjective::FromVector(const double* x, DamagedEnergyForm form) {
  FittedLabelParams fitted;
  const bool extended = form == DamagedEnergyForm::kWithClosedTerms;
  fitted.params[kC] = EnergyParams{std::exp(x[0]), std::exp(x[1]), 0.0, 1.0};
  fitted.params[kO] = EnergyParams{std::exp(x[2]), std::exp(x[3]), 0.0, 1.0};
  fitted.params[kD] = EnergyParams{extended ? std::exp(x[5]) : 0.0, extended ? std::exp(x[6]) : 0.0,
                                   std::exp(x[4]), 1.0};
  fitted.box_width = std::exp(x[kLogBox]);
  fitted.damaged_energy = form;
  return fitted;
}

LabelFitObjective::LabelFitObjective(const std::vector<LabelTrainingWindow>& windows,
                                     const LabelFitOptions& options)
    : damaged_closed_terms_(options.damaged_energy == DamagedEnergyForm::kWithClosedTerms),
      threads_(options.threads) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(error);
  internal::SobolWindowOptions prepare;
  prepare.k_neighbours = options.k_neighbours;
  prepare.fit_samples = options.fit_samples;
  prepare.seed = options.seed;
  prepare.require_positive_terms = true;
  prepare.threads = threads_;
  for (internal::SobolWindow& source : internal::PrepareSobolWindows(windows, prepare)) {
    if (!source.usable) {
      ++skipped_;
      continue;
    }
    Window window;
    window.n = source.n;
    window.label = source.label;
    window.variance_sum = source.variance_sum;
    window.roughness_sum = source.roughness_sum;
    window.unit_variance_sum = std::move(source.unit_variance_sum);
    window.unit_roughness_sum = std::move(source.unit_roughness_sum);
    windows_.push_back(std::move(window));
  }
}

double LabelFitObjective::WindowLoss(const Window& window, const double* x, double* gradient,
                                     std::array<double, kNumLabels>* log_posterior) const {
  std::array<double, kN> alpha{};
  for (int k = 0; k < kN; ++k) alpha[k] = std::exp(x[k]);
  const double box = alpha[kLogBox];
  const double box2 = box * box;
  const int samples = static_cast<int>(window.unit_variance_sum.size());
  std::array<double, kNumLabels> score{};
  // d score_L / d x, per label.
  std::array<std::array<double, kNumParams>, kNumLabels> d_score{};
  std::vector<double> log_w(samples);
  for (int label = 0; label < kNumLabels; ++label) {
    const LabelTerms data = TermsFor(label, alpha.data(), window.variance_sum, window.roughness_sum,
                                     window.n, damaged_closed_terms_);
    double energy = 0.0;
    for (int k = 0; k < data.count; ++k) energy += data.value[k];
    // log Z̄_L = log (1/M) Σ_m exp(−E_L(Δ·u_m)).
    double max_log_w = -std::numeric_limits<double>::infinity();
    for (int m = 0; m < samples; ++m) {
      const LabelTerms unit =
          TermsFor(label, alpha.data(), box2 * window.unit_variance_sum[m],
                   box * window.unit_roughness_sum[m], window.n, damaged_closed_terms_);
      double e = 0.0;
      for (int k = 0; k < unit.count; ++k) e += unit.value[k];
      log_w[m] = -e;
      max_log_w = std::max(max_log_w, log_w[m]);
    }
    double sum_w = 0.0;
    std::array<double, 3> mean_term{};  // E_w[value_k]
    double mean_box = 0.0;              // E_w[Σ_k p_k·value_k]
    for (int m = 0; m < samples; ++m) {
      const double w = std::exp(log_w[m] - max_log_w);
      sum_w += w;
      if (gradient != nullptr) {
        const LabelTerms unit =
            TermsFor(label, alpha.data(), box2 * window.unit_variance_sum[m],
                     box * window.unit_roughness_sum[m], window.n, damaged_closed_terms_);
        for (int k = 0; k < unit.count; ++k) {
          mean_term[k] += w * unit.value[k];
          mean_box += w * unit.box_power[k] * unit.value[k];
        }
      }
    }
    const double log_z = max_log_w + std::log(sum_w / samples);
    score[label] = -energy - log_z;
    if (gradient != nullptr) {
      for (int k = 0; k < data.count; ++k) {
        d_score[label][data.param[k]] = -data.value[k] + mean_term[k] / sum_w;
      }
      d_score[label][kLogBox] = mean_box / sum_w;
    }
  }
  return internal::CrossEntropy(score, d_score, window.label, gradient, log_posterior);
}

double LabelFitObjective::Evaluate(const double* x, double* gradient) const {
  return internal::MeanWindowLoss<kNumParams>(
      windows_.size(), threads_,
      [&](std::size_t i, double* g) { return WindowLoss(windows_[i], x, g, nullptr); }, gradient);
}

std::array<double, kNumLabels> LabelFitObjective::LogPosterior(int i, const double* x) const {
  std::array<double, kNumLabels> log_posterior{};
  WindowLoss(windows_.at(static_cast<std::size_t>(i)), x, nullptr, &log_posterior);
  return log_posterior;
}

LabelFitResult FitLabelParams(const std::vector<LabelTrainingWindow>& windows,
                              const LabelFitOptions& options) {
  LabelFitResult result;
  std::string error;
  if (!options.IsValid(&error)) {
    result.failure = error;
    return result;
  }
  try {
    const LabelFitObjective objective(windows, options);
    result.windows_used = objective.used();
    result.windows_skipped = objective.skipped();
    if (objective.used() == 0) {
      result.failure = "label fit has no usable training window (" +
                       std::to_string(windows.size()) +
                       " given; each needs >= k_neighbours + 1 finite points and a "
                       "non-constant temperature)";
      return result;
    }
    const std::array<double, kN> x0 = LabelFitObjective::ToVector(options.initial);
    std::vector<int> free = {0, 1, 2, 3, 4};
    if (options.damaged_energy == DamagedEnergyForm::kWithClosedTerms) {
      free.push_back(5);
      free.push_back(6);
    }
    if (options.fit_box_width) free.push_back(kLogBox);
    result.initial_log_loss = objective.Evaluate(x0.data(), nullptr);
    const internal::CrossEntropyMinimum<kN> minimum = internal::MinimizeCrossEntropy(
        objective, x0, free, options.prior_weight, options.max_iterations);
    const std::array<double, kN>& x = minimum.x;
    result.solver_report = minimum.report;
    result.iterations = minimum.iterations;
    if (!minimum.usable) {
      result.failure = "label fit: Ceres found no usable solution: " + result.solver_report;
      return result;
    }
    result.final_log_loss = objective.Evaluate(x.data(), nullptr);
    result.fitted = LabelFitObjective::FromVector(x.data(), options.damaged_energy);
    result.ok = true;
  } catch (const std::exception& exception) {
    result.failure = std::string("label fit failed: ") + exception.what();
  }
  return result;
}

}  // namespace thermo::core
