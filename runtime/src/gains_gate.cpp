#include "pneumo/runtime/gains_gate.hpp"

#include <cmath>
#include <sstream>

#include "pneumo/model/binding.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/validation_block.hpp"

namespace pneumo::runtime {
namespace {

[[noreturn]] void Refuse(const std::string& name, const std::string& pointer_and_what) {
  throw model::FormatError(name + ": " + pointer_and_what);
}

std::string Number(double x) {
  std::ostringstream s;
  s.precision(12);
  s << x;
  return s.str();
}

void RequireFinitePositive(const std::string& name, const char* pointer, double x) {
  if (!std::isfinite(x)) Refuse(name, std::string(pointer) + ": not a finite number");
  if (!(x > 0.0)) Refuse(name, std::string(pointer) + ": must be positive, found " + Number(x));
}

// Every number in the embedded model must be finite (the reader checks those it reads; this
// also covers the polynomials).
void RequireFiniteModel(const std::string& name, const model::Model& m) {
  const auto check = [&](const std::string& pointer, double x) {
    if (!std::isfinite(x)) Refuse(name, pointer + ": not a finite number");
  };
  const auto check_poly = [&](const std::string& pointer, const std::vector<double>& c) {
    if (c.empty()) Refuse(name, pointer + ": missing coefficients");
    for (std::size_t i = 0; i < c.size(); ++i) check(pointer + "/" + std::to_string(i), c[i]);
  };
  check("/model/geometry/area_P_m2", m.geometry.area_P_m2);
  check("/model/geometry/area_N_m2", m.geometry.area_N_m2);
  check("/model/geometry/stroke_m", m.geometry.stroke_m);
  check("/model/mechanics/mass_kg", m.mechanics.mass_kg);
  check("/model/supply_pressure_Pa", m.supply_pressure_Pa);
  check("/model/exhaust_pressure_Pa", m.exhaust_pressure_Pa);
  for (const auto& [chamber, flow] : {std::pair{"P", &m.flow.P}, std::pair{"N", &m.flow.N}}) {
    const std::string base = std::string("/model/flow/") + chamber;
    check_poly(base + "/phi_kg_per_s", flow->phi_kg_per_s);
    check_poly(base + "/psi_pos_kg_per_s_V", flow->psi_pos_kg_per_s_V);
    check_poly(base + "/psi_neg_kg_per_s_V", flow->psi_neg_kg_per_s_V);
  }
  if (!(m.mechanics.mass_kg > 0.0)) Refuse(name, "/model/mechanics/mass_kg: must be positive");
}

// Empty when the block makes its statement about these very gains, else "/pointer what". A
// certificate that does not hold is a statement too ("eq. 18 proves nothing here"): `proof` says
// which. A malformed block is not a problem to waive but a bad file: the reader throws.
std::string CertificateProblem(const model::Gains& g, const std::string& name, std::string* proof) {
  if (g.certificate.is_null()) return "/certificate: missing (no statement of what eq. 18 proves)";
  const model::CertificateBlock c = model::CertificateFromJson(g.certificate, name);
  if (std::string stale = model::BindingProblem(c.binds, g, "certificate"); !stale.empty()) return stale;
  *proof = c.holds ? "convergence proven by eq. 18 on " + Number(c.box_fraction) + " of the certificate's box"
                   : "convergence not proven: eq. 18 does not hold for these gains (the validation is all there is)";
  return {};
}

std::string ValidationProblem(const model::Gains& g, const std::string& name) {
  if (g.validation.is_null()) return "/validation: missing (the gains were not validated)";
  const model::ValidationBlock v = model::ValidationFromJson(g.validation, name);
  if (std::string stale = model::BindingProblem(v.binds, g, "validation"); !stale.empty()) return stale;
  if (!v.passed) return "/validation/passed is false";
  return {};
}

}  // namespace

void CheckSampleTime(const model::Gains& gains, const std::string& name,
                     double bench_sample_time_s) {
  const double Ts = gains.controller.sample_time_s;
  if (!(std::abs(Ts - bench_sample_time_s) <= kSampleTimeTolerance * Ts)) {
    Refuse(name, "/controller/sample_time_s: " + Number(Ts) + " s, but the bench samples every " +
                     Number(std::round(bench_sample_time_s * 1e7) / 1e7) + " s (more than " +
                     Number(kSampleTimeTolerance * 100) + " % apart)");
  }
}

GateResult CheckGains(const model::Gains& gains, const std::string& name,
                      double bench_sample_time_s, const GateOptions& options) {
  GateResult result = CheckGains(gains, name, options);
  CheckSampleTime(gains, name, bench_sample_time_s);
  return result;
}

GateResult CheckGains(const model::Gains& gains, const std::string& name,
                      const GateOptions& options) {
  const model::ControllerSettings& c = gains.controller;
  if (c.law != "twisting")
    Refuse(name, "/controller/law: expected \"twisting\", found \"" + c.law + "\"");
  RequireFinitePositive(name, "/controller/alpha_m", c.alpha_m);
  RequireFinitePositive(name, "/controller/alpha_M", c.alpha_M);
  RequireFinitePositive(name, "/controller/lambda_per_s", c.lambda_per_s);
  RequireFinitePositive(name, "/controller/sample_time_s", c.sample_time_s);
  RequireFinitePositive(name, "/controller/u_max_V", c.u_max_V);
  if (!(c.alpha_M > c.alpha_m)) {
    Refuse(name, "/controller/alpha_M: the twisting law needs alpha_M > alpha_m, found " +
                     Number(c.alpha_M) + " <= " + Number(c.alpha_m));
  }
  RequireFiniteModel(name, gains.model);

  GateResult result;
  const std::string certificate = CertificateProblem(gains, name, &result.proof);
  const std::string validation = ValidationProblem(gains, name);
  result.accepted = certificate.empty() && validation.empty();
  for (const std::string& problem : {certificate, validation}) {
    if (problem.empty()) continue;
    if (!options.allow_unverified) Refuse(name, problem + " (--allow-unverified runs it anyway)");
    result.waived.push_back(name + ": " + problem);
  }
  return result;
}

}  // namespace pneumo::runtime
