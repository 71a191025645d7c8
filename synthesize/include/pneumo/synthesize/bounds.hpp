// Certified bounds of eq. 16-17 over domain x uncertainty box x both signs of u x friction bounds.
//
//   A_bar = A - (B / B0) A0,   B_bar = B / B0                                 (formats.md)
//
// A, B: eq. 14 with the true parameters (mass M, viscous b, phi_true = (1 + d) phi and
// psi_true = (1 + e) psi pointwise and per chamber) and F = -(F_f + F_ext) / M, dF/dt = -F_f' / M,
// with |F_f| <= (1 + rho dry_rel) F_dry and |F_f'| <= rho dry_friction_rate. A0, B0: what the law
// computes (model::NominalDriftAndGain). Every entry of the box, the friction rate included, is
// scaled by rho = `box_fraction`, so rho = 0 is the nominal model with its Coulomb level.
//
// Two sides for every number: `upper` (for K_m: `lower`) is a rigorous enclosure from interval
// arithmetic with branch and bound; the other side is a value actually reached at a point of the
// domain (a global search with NLopt plus the branch and bound's own samples), with its witness.
// Refinement stops when (upper - lower) / |upper| < gap_tolerance or the box budget is spent.
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "pneumo/model/box.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/synthesize/domain.hpp"

namespace pneumo::synthesize {

struct BoundsOptions {
  double gap_tolerance{0.05};
  std::size_t max_boxes{300'000};     // interval evaluations per bound, over all threads
  int threads{2};
  int global_evaluations{500};        // NLopt evaluations per domain box (lower side)
};

// A point of domain x box x u-sign x friction at which a value is reached.
struct Witness {
  double p_P_Pa{}, p_N_Pa{}, y_m{}, v_m_s{}, ddy_ref_m_s2{}, dddy_ref_m_s3{};
  int u_sign{1};
  model::Perturbation perturbation;     // mass, viscous, phi_P/N, psi_P/N factors
  double friction_N{};                  // F_f
  double friction_rate_N_per_s{};       // dF_f/dt
  double value{};                       // the quantity at this point, by an independent eq. 14
};

// For a maximum (C, K_M, u_peak) `upper` is certified and `lower` was reached; for the minimum K_m
// `lower` is certified and `upper` was reached.
struct Bound {
  double upper{};
  double lower{};
  bool converged{};       // gap below tolerance before the budget ran out
  std::size_t boxes{};    // interval evaluations
  Witness witness;
  double relative_gap() const;
};

struct CertifiedBounds {
  double lambda_per_s{};
  Bound C, K_m, K_M;
};

CertifiedBounds ComputeBounds(const model::Model& nominal, const model::UncertaintyBox& box,
                              double box_fraction, const Domain& domain, double lambda_per_s,
                              const BoundsOptions& options = {});

// u_peak = max over the domain of the |u| the law can ask for before clipping:
// max over sgn u of max(0, alpha_M - sgn(u) A0) / B0(sgn u) (eq. 15 with |v_c| <= alpha_M).
// Independent of the box (A0, B0 are nominal).
Bound ComputeUPeak(const model::Model& nominal, const Domain& domain, double lambda_per_s,
                   double alpha_M, const BoundsOptions& options = {});

nlohmann::json ToJson(const Witness& witness, const model::Model& nominal);

}  // namespace pneumo::synthesize
