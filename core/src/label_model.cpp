// Normalised-statistics energies of the robust labeling (label_model.h): the
// two statistics, the energies, the model's hash and its calibration.
#include "thermo/core/label_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace thermo::core {
namespace {

constexpr double kPiForContext = 3.14159265358979323846;

bool PositiveFinite(double value) { return value > 0.0 && std::isfinite(value); }

std::uint64_t FnvDouble(std::uint64_t hash, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  for (int byte = 0; byte < 8; ++byte) {
    hash ^= (bits >> (8 * byte)) & 0xffu;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

}  // namespace

bool LogStatModel::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  for (int label = 0; label < kNumLabels; ++label) {
    const LogStatParams& p = labels[label];
    const std::string name = ToString(static_cast<WindowLabel>(label));
    if (!std::isfinite(p.var_mean) || !std::isfinite(p.ratio_mean)) {
      return fail("label model " + name + ": var_mean and ratio_mean must be finite");
    }
    if (!PositiveFinite(p.var_width) || !PositiveFinite(p.ratio_width)) {
      return fail("label model " + name + ": var_width and ratio_width must be finite and > 0");
    }
  }
  if (!PositiveFinite(box_width))
    return fail("label model box_width (Δ, K) must be finite and > 0");
  if (!PositiveFinite(variance_floor_k2) || !PositiveFinite(roughness_floor_k)) {
    return fail("label model variance_floor_k2 and roughness_floor_k must be finite and > 0");
  }
  if (!PositiveFinite(tail_dof)) return fail("label model tail_dof (ν) must be finite and > 0");
  if (use_context) {
    if (!(tail_dof > 1.0)) return fail("label model tail_dof (ν) must be > 1 with use_context");
    for (int label = 0; label < kNumLabels; ++label) {
      for (int k = 0; k < kNumContextFeatures; ++k) {
        const ContextParams& c = context[label][k];
        if (!std::isfinite(c.mean) || !PositiveFinite(c.width)) {
          return fail("label model context " +
                      std::string(ToString(static_cast<WindowLabel>(label))) + "/" +
                      ToString(static_cast<ContextFeature>(k)) +
                      ": mean must be finite and width finite and > 0");
        }
      }
    }
  }
  if (!PositiveFinite(posterior_temperature)) {
    return fail("label model posterior_temperature (τ) must be finite and > 0");
  }
  if (std::string why; !forest.IsValid(&why)) return fail(why);
  if (open_mixture) {
    if (!use_context) return fail("label model open_mixture needs use_context");
    if (!(open_second_weight > 0.0 && open_second_weight < 1.0)) {
      return fail("label model open_second_weight (π) must be in (0, 1)");
    }
    for (int k = 0; k < kNumContextFeatures; ++k) {
      const ContextParams& c = open_second[k];
      if (!std::isfinite(c.mean) || !PositiveFinite(c.width)) {
        return fail("label model open_second/" +
                    std::string(ToString(static_cast<ContextFeature>(k))) +
                    ": mean must be finite and width finite and > 0");
      }
    }
  }
  return true;
}

LogStatFeatures ComputeLogStatFeatures(const EnergyTerms& terms, int n, const LogStatModel& model) {
  const double nd = static_cast<double>(n);
  const double variance = terms.variance_sum / nd + model.variance_floor_k2;
  const double roughness = terms.roughness_sum / nd + model.roughness_floor_k;
  LogStatFeatures features;
  features.log_variance = std::log(variance);
  features.log_ratio = std::log(roughness) - 0.5 * features.log_variance;
  return features;
}

double LogStatEnergy(const LogStatParams& params, const LogStatFeatures& features, double nu) {
  const double za = (features.log_variance - params.var_mean) / params.var_width;
  const double zb = (features.log_ratio - params.ratio_mean) / params.ratio_width;
  return 0.5 * nu * (std::log1p(za * za / nu) + std::log1p(zb * zb / nu));
}

double ContextEnergy(const ContextParams& params, double f, double nu) {
  const double z = (f - params.mean) / params.width;
  return 0.5 * nu * std::log1p(z * z / nu);
}

double ContextLogZ(const ContextParams& params, double nu) {
  // ∫ (1 + z²/ν)^(−ν/2) dz over ℝ = √(νπ)·Γ((ν−1)/2)/Γ(ν/2) for the exponent
  // ν/2; with E = ν/2·log(1 + z²/ν) that is the Student-t kernel of ν − 1
  // degrees of freedom scaled by √(ν/(ν−1)). Finite for ν > 1.
  const double log_kernel =
      0.5 * std::log(nu * kPiForContext) + std::lgamma(0.5 * (nu - 1.0)) - std::lgamma(0.5 * nu);
  return std::log(params.width) + log_kernel;
}

void ContextTerms(const LogStatModel& model, int label,
                  const std::array<double, kNumContextFeatures>& features, double* energy,
                  double* log_z) {
  *energy = 0.0;
  *log_z = 0.0;
  if (!model.use_context) return;
  double second_energy = 0.0, second_log_z = 0.0;
  const bool mixture = model.open_mixture && label == static_cast<int>(WindowLabel::kOpen);
  for (int k = 0; k < kNumContextFeatures; ++k) {
    // Unknown (NaN) or unused: marginalised out.
    if (!std::isfinite(features[k]) || !model.UsesContext(k)) continue;
    const ContextParams& params = model.context[label][k];
    *energy += ContextEnergy(params, features[k], model.tail_dof);
    *log_z += ContextLogZ(params, model.tail_dof);
    if (mixture) {
      second_energy += ContextEnergy(model.open_second[k], features[k], model.tail_dof);
      second_log_z += ContextLogZ(model.open_second[k], model.tail_dof);
    }
  }
  if (!mixture) return;
  // log p = log((1 − π)·e^{−E1 − log Z1} + π·e^{−E2 − log Z2}), by log-sum-exp.
  const double first = std::log1p(-model.open_second_weight) - *energy - *log_z;
  const double second = std::log(model.open_second_weight) - second_energy - second_log_z;
  const double top = std::max(first, second);
  *energy = -(top + std::log(std::exp(first - top) + std::exp(second - top)));
  *log_z = 0.0;
}

std::uint64_t HashLogStatModel(const LogStatModel& model) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (const LogStatParams& p : model.labels) {
    hash = FnvDouble(hash, p.var_mean);
    hash = FnvDouble(hash, p.var_width);
    hash = FnvDouble(hash, p.ratio_mean);
    hash = FnvDouble(hash, p.ratio_width);
  }
  hash = FnvDouble(hash, model.box_width);
  hash = FnvDouble(hash, model.variance_floor_k2);
  hash = FnvDouble(hash, model.roughness_floor_k);
  hash = FnvDouble(hash, model.tail_dof);
  if (model.UsesForest()) hash = HashLabelForest(model.forest, hash);
  // The context factors do not enter the box Z (their Z is closed form), but a
  // cached box Z is keyed by the whole model: include them when used.
  if (model.use_context) {
    hash = FnvDouble(hash, static_cast<double>(model.context_mask));
    for (const auto& per_label : model.context) {
      for (const ContextParams& c : per_label) {
        hash = FnvDouble(hash, c.mean);
        hash = FnvDouble(hash, c.width);
      }
    }
    if (model.open_mixture) {
      hash = FnvDouble(hash, model.open_second_weight);
      for (const ContextParams& c : model.open_second) {
        hash = FnvDouble(hash, c.mean);
        hash = FnvDouble(hash, c.width);
      }
    }
  }
  return hash;
}

std::array<double, kNumLabels> TemperedPosterior(const std::array<double, kNumLabels>& posterior,
                                                 double temperature) {
  std::array<double, kNumLabels> log_p{};
  double max_log = -std::numeric_limits<double>::infinity();
  for (int l = 0; l < kNumLabels; ++l) {
    log_p[l] = std::log(std::max(posterior[l], 1e-300)) / temperature;
    max_log = std::max(max_log, log_p[l]);
  }
  double total = 0.0;
  for (double v : log_p) total += std::exp(v - max_log);
  std::array<double, kNumLabels> out{};
  for (int l = 0; l < kNumLabels; ++l) out[l] = std::exp(log_p[l] - max_log) / total;
  return out;
}

double MeanLogLoss(const std::vector<std::array<double, kNumLabels>>& posteriors,
                   const std::vector<int>& labels, double temperature) {
  if (posteriors.empty()) return 0.0;
  double loss = 0.0;
  for (std::size_t i = 0; i < posteriors.size(); ++i) {
    const std::array<double, kNumLabels> p = TemperedPosterior(posteriors[i], temperature);
    loss -= std::log(std::max(p[static_cast<std::size_t>(labels[i])], 1e-300));
  }
  return loss / static_cast<double>(posteriors.size());
}

double FitPosteriorTemperature(const std::vector<std::array<double, kNumLabels>>& posteriors,
                               const std::vector<int>& labels) {
  if (posteriors.empty() || posteriors.size() != labels.size()) return 1.0;
  // Golden-section search on log τ in [log 0.05, log 20]: the log loss of a
  // temperature-scaled softmax is convex in 1/τ, so unimodal in log τ.
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = std::log(0.05), b = std::log(20.0);
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = MeanLogLoss(posteriors, labels, std::exp(c));
  double fd = MeanLogLoss(posteriors, labels, std::exp(d));
  for (int iteration = 0; iteration < 80; ++iteration) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - ratio * (b - a);
      fc = MeanLogLoss(posteriors, labels, std::exp(c));
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + ratio * (b - a);
      fd = MeanLogLoss(posteriors, labels, std::exp(d));
    }
  }
  return std::exp(0.5 * (a + b));
}

double ExpectedCalibrationError(const std::vector<std::array<double, kNumLabels>>& posteriors,
                                const std::vector<int>& labels, int bins) {
  if (posteriors.empty() || posteriors.size() != labels.size() || bins < 1) return 0.0;
  std::vector<double> confidence(static_cast<std::size_t>(bins), 0.0);
  std::vector<double> correct(static_cast<std::size_t>(bins), 0.0);
  for (std::size_t i = 0; i < posteriors.size(); ++i) {
    const auto best = std::max_element(posteriors[i].begin(), posteriors[i].end());
    const double p = *best;
    const int b = std::clamp(static_cast<int>(p * bins), 0, bins - 1);
    confidence[static_cast<std::size_t>(b)] += p;
    correct[static_cast<std::size_t>(b)] += (best - posteriors[i].begin()) == labels[i] ? 1.0 : 0.0;
  }
  double ece = 0.0;
  for (int b = 0; b < bins; ++b) ece += std::abs(correct[b] - confidence[b]);
  return ece / static_cast<double>(posteriors.size());
}

}  // namespace thermo::core
