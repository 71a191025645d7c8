// The certificate block of formats.md.
#include "pneumo/model/json_io.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::synthesize {
namespace {

nlohmann::json Gap(const Bound& b) {
  return {{"relative_gap", b.relative_gap()}, {"converged", b.converged}, {"boxes", b.boxes}};
}

}  // namespace

nlohmann::json ToJson(const Certificate& c, const model::Model& nominal) {
  const CertifiedBounds& b = c.bounds;
  nlohmann::json j;
  j["method"] = "interval-branch-and-bound";
  j["box"] = model::ToJson(c.box);
  j["box_fraction"] = c.box_fraction;
  j["domain"] = ToJson(c.domain);
  j["C"] = {{"upper", b.C.upper}, {"lower", b.C.lower}, {"witness", ToJson(b.C.witness, nominal)}};
  j["K_m"] = {{"lower", b.K_m.lower},
              {"upper", b.K_m.upper},
              {"witness", ToJson(b.K_m.witness, nominal)}};
  j["K_M"] = {{"upper", b.K_M.upper},
              {"lower", b.K_M.lower},
              {"witness", ToJson(b.K_M.witness, nominal)}};
  j["conditions"] = {{"alpha_m_Km_minus_C", c.alpha_m_Km_minus_C},
                     {"twisting_margin", c.twisting_margin},
                     {"u_peak_V", c.u_peak_V}};
  j["holds"] = c.holds;
  j["details"] = {
      {"lambda_per_s", b.lambda_per_s},
      {"u_max_V", c.u_max_V},
      {"B0_lower_m_s3_per_V", c.min_B0},
      {"u_peak", {{"upper", c.u_peak.upper},
                  {"lower", c.u_peak.lower},
                  {"witness", ToJson(c.u_peak.witness, nominal)}}},
      {"refinement", {{"C", Gap(b.C)}, {"K_m", Gap(b.K_m)}, {"K_M", Gap(b.K_M)},
                      {"u_peak", Gap(c.u_peak)}}},
      {"assumptions",
       "box_fraction scales every entry of the box; |F_f| <= (1 + box_fraction * "
       "dry_friction_rel) dry_friction_N; |dF_f/dt| <= box_fraction * dry_friction_rate_N_per_s; "
       "phi, psi uncertain pointwise and per chamber, |phi_true - phi| <= box_fraction * "
       "(phi_rel |phi| + phi_abs_kg_per_s); both signs of u; interval arithmetic "
       "rounded outwards by one ulp per operation"}};
  return j;
}

}  // namespace pneumo::synthesize
