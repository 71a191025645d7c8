// The operating domain over which synthesis bounds C, K_m, K_M: a union of boxes in
// (p_P, p_N, y, v, d2y_ref/dt2, d3y_ref/dt3), the certificate's `domain.boxes` (formats.md).
// Outside these boxes nothing is claimed.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumo/model/box.hpp"
#include "pneumo/model/params.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::synthesize {

struct Range {
  double lo{};
  double hi{};
};

struct DomainBox {
  Range p_P_Pa, p_N_Pa, y_m, v_m_s, ddy_ref_m_s2, dddy_ref_m_s3;
};

using Domain = std::vector<DomainBox>;

enum class DomainKind { kPaper, kTube };

// The paper's state box (section IV): pressures from exhaust to supply (1-7 bar on the paper's
// rig), |y| <= 0.4 stroke (+-0.2 m on the 0.5 m cylinder), |v| <= 1 m/s, and the reference's
// acceleration and jerk over their whole range along `trajectory` (sampled every 0.5 ms, then
// widened by 1 %).
Domain PaperDomain(const model::Model& model, const model::Trajectory& trajectory);

// A tube around the reference: one box per time slice. y and v are the reference's ranges in the
// slice plus margins; pressures are the range of nominal closed-loop simulations (the model
// itself, ideal sensors, the law with `sim_*` gains) at the masses M0 * `sim_mass_factors`
// (default: the nominal mass only; add e.g. 0.5 and 1.5 for Table I's mass range), plus a margin,
// clipped to [exhaust, supply]. Boxes contained in another are dropped.
struct TubeOptions {
  double slice_s{0.05};
  double position_margin_m{0.01};
  double velocity_margin_m_s{0.1};
  double pressure_margin_Pa{0.3e5};
  std::vector<double> sim_mass_factors{1.0};
  double sim_alpha_m{20.0};
  double sim_alpha_M{80.0};
  double sim_lambda_per_s{15.0};
  double sample_time_s{0.004};
  double u_max_V{10.0};
};
Domain TubeDomain(const model::Model& model, const model::UncertaintyBox& box,
                  const model::Trajectory& trajectory, const TubeOptions& options = {});

// formats.md layout: {"boxes": [{"p_P_Pa": [lo, hi], ...}, ...]}.
nlohmann::json ToJson(const Domain& domain);
// Throws model::FormatError naming `name` and the JSON path on a malformed block.
Domain DomainFromJson(const nlohmann::json& j, const std::string& name, const std::string& pointer);

}  // namespace pneumo::synthesize
