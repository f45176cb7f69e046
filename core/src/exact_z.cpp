// Exact normalization constants by ordering/simplex Gauss–Legendre quadrature
// and the slower references that check it (docs/z-math.md).
#include "thermo/core/exact_z.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "thermo/base/parallel.h"

namespace thermo::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kBrutePanels = 8;

// Neumaier-compensated sum: the exact method adds up to ~10^9 positive terms
// and must keep 12+ digits.
struct CompensatedSum {
  double sum = 0.0;
  double carry = 0.0;
  void Add(double value) {
    const double next = sum + value;
    if (std::abs(sum) >= std::abs(value)) {
      carry += (sum - next) + value;
    } else {
      carry += (value - next) + sum;
    }
    sum = next;
  }
  double Value() const { return sum + carry; }
};

struct OrderingSums {
  CompensatedSum mass;
  CompensatedSum first_moment;
  CompensatedSum box;
};

double SafeLog(double x) {
  return x > 0.0 ? std::log(x) : -std::numeric_limits<double>::infinity();
}

// The Legendre polynomial P_m and its derivative at x (|x| < 1), by the
// three-term recurrence.
struct Legendre {
  double value;
  double derivative;
};
Legendre LegendreAt(int m, double x) {
  double p0 = 1.0;
  double p1 = x;
  for (int degree = 2; degree <= m; ++degree) {
    const double p2 = ((2.0 * degree - 1.0) * x * p1 - (degree - 1.0) * p0) / degree;
    p0 = p1;
    p1 = p2;
  }
  return {p1, m * (x * p1 - p0) / (x * x - 1.0)};
}

}  // namespace

void GaussLegendreRule(int m, std::vector<double>* nodes, std::vector<double>* weights) {
  if (m < 1 || m > 512) {
    throw std::invalid_argument("Gauss-Legendre node count must be in [1, 512], is " +
                                std::to_string(m));
  }
  nodes->assign(m, 0.0);
  weights->assign(m, 0.0);
  // Newton iteration on P_m from the Chebyshev-like initial guesses; the
  // rule on [−1, 1] is mapped to [0, 1].
  for (int i = 0; i < (m + 1) / 2; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (m + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      const Legendre p = LegendreAt(m, x);
      derivative = p.derivative;
      const double step = p.value / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // Recompute the derivative at the converged node for the weight.
    derivative = LegendreAt(m, x).derivative;
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    (*nodes)[i] = 0.5 * (1.0 - x);
    (*nodes)[m - 1 - i] = 0.5 * (1.0 + x);
    (*weights)[i] = 0.5 * weight;
    (*weights)[m - 1 - i] = 0.5 * weight;
  }
}

ShiftQuotientIntegrals ExactShiftQuotient(int d, const LogWeightFn& log_weight, double gap_limit,
                                          int nodes, int threads) {
  if (d < 2 || d > 6) {
    throw std::invalid_argument("exact Z needs 2 <= d <= 6 variables, got " + std::to_string(d));
  }
  if (!(gap_limit > 0.0) || !std::isfinite(gap_limit)) {
    throw std::invalid_argument("exact Z needs a finite box width / gap limit > 0");
  }
  if (nodes < 2) throw std::invalid_argument("exact Z needs at least 2 quadrature nodes");
  std::vector<double> u;
  std::vector<double> w;
  GaussLegendreRule(nodes, &u, &w);

  // Orderings up to reflection (t → −t reverses an ordering and its gaps and
  // leaves every label energy unchanged): keep perm[0] < perm[d−1], count twice.
  std::vector<std::vector<int>> orderings;
  std::vector<int> perm(d);
  std::iota(perm.begin(), perm.end(), 0);
  do {
    if (perm.front() < perm.back()) orderings.push_back(perm);
  } while (std::next_permutation(perm.begin(), perm.end()));

  // Total gap s = Σg on geometric panels [L·2^{−p−1}, L·2^{−p}] plus [0, L·2^{−P}]:
  // open and damaged weights behave like exp(−b/s) or exp(−b/s²) at s → 0,
  // smooth but not analytic there, and panels graded towards 0 keep
  // Gauss–Legendre converging exponentially on each.
  constexpr int kPanels = 12;
  std::vector<double> s_nodes;
  std::vector<double> s_weights;
  for (int panel = 0; panel <= kPanels; ++panel) {
    const double hi = gap_limit * std::ldexp(1.0, -panel);
    const double lo = panel == kPanels ? 0.0 : 0.5 * hi;
    for (int node = 0; node < nodes; ++node) {
      s_nodes.push_back(lo + (hi - lo) * u[node]);
      s_weights.push_back((hi - lo) * w[node]);
    }
  }
  const int directions = d - 2;  // free coordinates of θ = g/s on the unit simplex
  // dg = s^{d−2} ds dθ: fold s^{d−2} into the s weights.
  for (std::size_t node = 0; node < s_nodes.size(); ++node) {
    s_weights[node] *= std::pow(s_nodes[node], directions);
  }
  std::vector<OrderingSums> sums(orderings.size());
  auto integrate_ordering = [&](std::size_t index) {
    const std::vector<int>& order = orderings[index];
    std::vector<double> theta(d - 1, 0.0);
    std::vector<double> t(d, 0.0);
    OrderingSums acc;
    auto leaf = [&](double theta_weight) {
      double mass = 0.0;
      double first_moment = 0.0;
      double box = 0.0;
      for (std::size_t node = 0; node < s_nodes.size(); ++node) {
        const double total_gap = s_nodes[node];
        t[order[0]] = 0.0;
        for (int i = 0; i + 1 < d; ++i) t[order[i + 1]] = t[order[i]] + total_gap * theta[i];
        const double log_value = log_weight(t.data());
        if (!(log_value > -std::numeric_limits<double>::infinity())) continue;
        const double value = std::exp(log_value) * s_weights[node];
        mass += value;
        first_moment += value * total_gap;
        box += value * (gap_limit - total_gap);
      }
      acc.mass.Add(theta_weight * mass);
      acc.first_moment.Add(theta_weight * first_moment);
      acc.box.Add(theta_weight * box);
    };
    // Collapsed coordinates on the simplex Σθ = 1: θ_k = r_k·u_k with r_1 = 1,
    // r_{k+1} = r_k(1 − u_k), the last θ takes the rest; Jacobian Π r_k.
    auto recurse = [&](auto&& self, int level, double remaining, double jacobian_weight) -> void {
      if (level == directions) {
        theta[level] = remaining;
        leaf(jacobian_weight);
        return;
      }
      for (int node = 0; node < nodes; ++node) {
        theta[level] = remaining * u[node];
        self(self, level + 1, remaining - theta[level], jacobian_weight * remaining * w[node]);
      }
    };
    recurse(recurse, 0, 1.0, 1.0);
    sums[index] = acc;
  };

  // One ordering per chunk; each writes only its own sums.
  base::ParallelFor(orderings.size(), 1, std::max(1, threads),
                    [&](std::size_t begin, std::size_t) { integrate_ordering(begin); });
  OrderingSums total;
  for (const OrderingSums& s : sums) {  // fixed order: same result for any thread count
    total.mass.Add(s.mass.Value());
    total.first_moment.Add(s.first_moment.Value());
    total.box.Add(s.box.Value());
  }
  ShiftQuotientIntegrals result;
  result.log_mass = SafeLog(2.0 * total.mass.Value());
  result.log_first_moment = SafeLog(2.0 * total.first_moment.Value());
  result.log_box = SafeLog(2.0 * total.box.Value());
  return result;
}

double ExactBoxLogZ(int d, const LogWeightFn& log_weight, double box_width, int nodes,
                    int threads) {
  return ExactShiftQuotient(d, log_weight, box_width, nodes, threads).log_box;
}

double BruteForceBoxLogZ(int d, const LogWeightFn& log_weight, double box_width, int nodes) {
  if (d < 1 || d > 3) {
    throw std::invalid_argument("brute-force Z supports 1 <= d <= 3, got " + std::to_string(d));
  }
  if (!(box_width > 0.0) || !std::isfinite(box_width)) {
    throw std::invalid_argument("brute-force Z needs a finite box width > 0");
  }
  std::vector<double> u;
  std::vector<double> w;
  GaussLegendreRule(nodes, &u, &w);
  std::vector<double> t(d, 0.0);
  auto recurse = [&](auto&& self, int level) -> double {
    if (level == d) {
      const double log_value = log_weight(t.data());
      return log_value > -std::numeric_limits<double>::infinity() ? std::exp(log_value) : 0.0;
    }
    // Breakpoints: the box ends and every outer coordinate (kinks of |t_l − t_i|).
    std::vector<double> breaks = {0.0, box_width};
    for (int i = 0; i < level; ++i) breaks.push_back(t[i]);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    // Each segment is cut in halves graded geometrically towards its ends, where
    // open/damaged weights have exp(−b/x)-type (smooth, non-analytic) points.
    CompensatedSum integral;
    for (std::size_t segment = 0; segment + 1 < breaks.size(); ++segment) {
      const double lo = breaks[segment];
      const double hi = breaks[segment + 1];
      if (hi <= lo) continue;
      const double half = 0.5 * (hi - lo);
      for (int side = 0; side < 2; ++side) {
        for (int panel = 0; panel <= kBrutePanels; ++panel) {
          const double outer = half * std::ldexp(1.0, -panel);
          const double inner = panel == kBrutePanels ? 0.0 : 0.5 * outer;
          const double width = outer - inner;
          for (int node = 0; node < nodes; ++node) {
            const double offset = inner + width * u[node];  // distance from the end
            t[level] = side == 0 ? lo + offset : hi - offset;
            integral.Add(width * w[node] * self(self, level + 1));
          }
        }
      }
    }
    return integral.Value();
  };
  return SafeLog(recurse(recurse, 0));
}

double GaussianClosedLogZ(int n, double a_var, double temperature) {
  if (n < 2 || !(a_var > 0.0) || !(temperature > 0.0)) {
    throw std::invalid_argument("Gaussian Z_C needs n >= 2, a_var > 0 and T > 0");
  }
  return 0.5 * (n - 1) * std::log(kPi * n * temperature / a_var);
}

}  // namespace thermo::core
