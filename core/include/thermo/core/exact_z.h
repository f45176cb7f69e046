// Exact references for the normalization constants of docs/z-math.md, used as
// ground truth for every Monte Carlo estimator of Z (paper Eq. 6). Works for
// any shift-invariant weight w(t) = exp(−E(t)/T) of a few variables (d ≤ 5):
// the box [0, Δ]^d splits into the d! orderings of t; inside one ordering every
// |t_i − t_j| is linear in the sorted gaps g ≥ 0, the common shift integrates to
// (Δ − Σg), and Gauss–Legendre quadrature on the collapsed simplex converges
// spectrally. An iterated Gauss–Legendre rule with breakpoints at the kinks
// (d ≤ 3) and the closed-form Gaussian Z_C check it.
#pragma once

#include <functional>
#include <vector>

namespace thermo::core {

// log w(t) = −E(t)/T for t[0..d); may return −inf. Must be invariant to adding
// one constant to all t (every label energy is).
using LogWeightFn = std::function<double(const double* t)>;

// Gauss–Legendre rule with m nodes on [0, 1] (nodes ascending, weights sum 1).
// Precondition: 1 <= m <= 512.
void GaussLegendreRule(int m, std::vector<double>* nodes, std::vector<double>* weights);

// Integrals over the shift quotient of ℝ^d (coordinates: the d! orderings times
// the sorted gaps g ∈ ℝ^{d−1}_+, measure dg) restricted to Σg <= gap_limit.
struct ShiftQuotientIntegrals {
  double log_mass = 0.0;        // log A = log Σ_σ ∫ w dg
  double log_first_moment = 0;  // log B = log Σ_σ ∫ (Σg) w dg
  double log_box = 0.0;         // log ∫ (gap_limit − Σg) w dg = log Z on [0, gap_limit]^d
};

// A, B and the box integral with `nodes` Gauss–Legendre nodes per simplex
// dimension, using the t → −t symmetry to visit half the orderings. Throws
// std::invalid_argument for d < 2, d > 6, gap_limit <= 0 or nodes < 2.
ShiftQuotientIntegrals ExactShiftQuotient(int d, const LogWeightFn& log_weight, double gap_limit,
                                          int nodes, int threads = 1);

// log Z = log ∫_{[0,Δ]^d} w(t) dt by the ordering/simplex method (docs/z-math.md).
// 10+ digits for smooth label energies with nodes ≈ 24–40 (tests check the
// convergence in nodes). Same preconditions as ExactShiftQuotient.
double ExactBoxLogZ(int d, const LogWeightFn& log_weight, double box_width, int nodes,
                    int threads = 1);

// Slow independent reference for d <= 3: iterated Gauss–Legendre on the box
// itself, splitting each inner interval at the outer coordinates (where the
// |t_i − t_j| kinks are). Throws std::invalid_argument for d outside [1, 3].
double BruteForceBoxLogZ(int d, const LogWeightFn& log_weight, double box_width, int nodes);

// Closed form with a_smooth = 0 and the mean fixed instead of a box:
// Z_C = (π·n·T/a_var)^((n−1)/2) for E_C = a_var·Σ(t−μ)²/n, the integral over the
// hyperplane Σt = const with its own Lebesgue measure. (The gap measure dg of
// ExactShiftQuotient is √n times that measure, so log A = log Z_C + ½·log n.)
double GaussianClosedLogZ(int n, double a_var, double temperature);

}  // namespace thermo::core
