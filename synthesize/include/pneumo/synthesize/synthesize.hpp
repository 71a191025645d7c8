// Synthesis of the twisting law's gains (alpha_m, alpha_M, lambda) with a certificate, and the
// check of any gains against eq. 18 and saturation.
//
// For a box fraction rho the conditions are, with the certified bounds of bounds.hpp,
//   K_m alpha_m >= (1 + margin) C(lambda)                                       (eq. 18, first)
//   K_m alpha_M - C(lambda) >= (1 + margin) (K_M alpha_m + C(lambda))            (eq. 18, second)
//   u_peak(lambda, alpha_M) <= u_max                                             (saturation)
// How lambda is handled: for fixed state and parameters A_bar is affine in lambda, so
// C(lambda) = sup |A_bar| is convex in lambda; the same holds for U(lambda) = sup (-sgn(u) A0)/B0.
// Both are certified at a grid of lambdas; between grid points the chord of certified values is a
// rigorous upper bound (a convex function lies below its chords), written as c >= l_i(lambda) for
// every chord line l_i (a smooth NLP). u_peak <= U(lambda) + alpha_M sup(1/B0). The chosen lambda
// is then certified directly (C, K_m, K_M, u_peak at that lambda and alpha_M) and `holds` is
// decided on those numbers only.
//
// Objective `kAccuracy` (default): the sampled twisting algorithm keeps |s| <= mu0 L tau^2 with
// L = C + K_M alpha_M the bound on |s''| (Levant 2003, Thm 4), and the error of the first-order
// filter s = de + lambda e is then <= |s| / lambda. We take mu0 = 1 and minimize
// (C(lambda) + K_M alpha_M) tau^2 / lambda [m]. `kEffort` minimizes alpha_M.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/model/box.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/synthesize/bounds.hpp"
#include "pneumo/synthesize/domain.hpp"

namespace pneumo::synthesize {

enum class Solver { kNlopt, kIpopt };
enum class Objective { kAccuracy, kEffort };

struct GainSearchOptions {
  Solver solver{Solver::kNlopt};
  Objective objective{Objective::kAccuracy};
  double condition_margin{0.10};  // relative margin on both inequalities of eq. 18
  double sample_time_s{0.004};
  double u_max_V{10.0};
};

// The bounds the gain search sees for one box fraction (see the header comment).
struct GainModel {
  std::vector<double> lambda_per_s;  // increasing grid
  std::vector<double> C;             // certified C(lambda_i)
  std::vector<double> U;             // certified U(lambda_i) = u_peak at alpha_M = 0
  double Q{};                        // certified sup 1 / B0
  double K_m{}, K_M{};
};

struct GainSearchResult {
  bool feasible{};      // gains exist under the model
  bool converged{};     // the solver reported success
  double alpha_m{}, alpha_M{}, lambda_per_s{};
  double objective{};   // [m] for kAccuracy, [m/s^3] for kEffort
  int iterations{};
  std::string status;   // the backend's own words
};

// The smallest alpha_m, alpha_M meeting eq. 18 with the margin for a given C (exposed for checks).
void MinimalAlphas(double C, double K_m, double K_M, double margin, double* alpha_m,
                   double* alpha_M);

GainSearchResult SearchGains(const GainModel& model, const GainSearchOptions& options);

struct SynthesizeOptions {
  DomainKind domain_kind{DomainKind::kPaper};
  TubeOptions tube;
  GainSearchOptions search;
  BoundsOptions bounds;
  std::vector<double> lambda_grid_per_s{2.0, 4.0, 7.0, 12.0, 20.0, 35.0, 60.0};
  double fraction_tolerance{0.01};  // bisection stops when the bracket is narrower
  // Progress lines for long runs (the CLI prints them on stderr); may be empty.
  std::function<void(const std::string&)> progress;
};

struct Certificate {
  model::UncertaintyBox box;
  double box_fraction{1.0};
  Domain domain;
  CertifiedBounds bounds;
  Bound u_peak;
  double alpha_m_Km_minus_C{};
  double twisting_margin{};
  double u_peak_V{};
  double u_max_V{};
  double min_B0{};  // certified lower bound of B0 over the domain [m/s^3 per V] (explanations)
  bool holds{};
};

struct SynthesizeResult {
  bool full_box_feasible{};  // gains exist for box_fraction = 1
  bool found{};              // gains (for `box_fraction`) were found and certified
  double box_fraction{};     // 1, or the largest feasible fraction found by bisection
  GainSearchResult search;
  Certificate certificate;
  model::Gains gains;        // controller + embedded model + certificate JSON (when found)
  std::string message;       // plain words: what was found, or why nothing was
};

SynthesizeResult Synthesize(const model::Model& nominal, const model::UncertaintyBox& box,
                            const model::Trajectory& trajectory, const SynthesizeOptions& options);

// The part of the gain model that does not depend on the box: U(lambda_i) and Q (A0, B0 are
// nominal), computed once per domain.
struct NominalPart {
  std::vector<double> U;
  double Q{};
};
NominalPart ComputeNominalPart(const model::Model& nominal, const Domain& domain,
                               const SynthesizeOptions& options);

// Gains exist for this fraction under the certified gain model (the predicate the bisection uses).
struct FractionCheck {
  bool feasible{};
  GainModel model;
};
FractionCheck CheckFraction(const model::Model& nominal, const model::UncertaintyBox& box,
                            double fraction, const Domain& domain, const NominalPart& part,
                            const SynthesizeOptions& options);

// Largest rho in [0, 1] with feasible(rho) true, by bisection to `tolerance`, assuming
// monotonicity; -1 when feasible(0) is false.
double LargestFeasibleFraction(const std::function<bool(double)>& feasible, double tolerance);

// Certifies the given gains: bounds at their lambda, u_peak at their alpha_M, the conditions.
Certificate Certify(const model::Model& nominal, const model::UncertaintyBox& box,
                    double fraction, const Domain& domain, const model::ControllerSettings& gains,
                    const BoundsOptions& options);

// formats.md's certificate block (plus "details": lambda, gaps, the u_peak witness, assumptions).
nlohmann::json ToJson(const Certificate& certificate, const model::Model& nominal);

}  // namespace pneumo::synthesize
