// The synthesis pipeline: domain, certified gain model, feasibility (bisection on the box fraction
// when the full box has no gains), gain search, direct certification of the chosen gains.
#include "pneumo/model/binding.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/synthesize/synthesize.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace pneumo::synthesize {
namespace {

void Say(const SynthesizeOptions& o, const std::string& line) {
  if (o.progress) o.progress(line);
}

}  // namespace

SynthesizeResult Synthesize(const model::Model& nominal, const model::UncertaintyBox& box,
                            const model::Trajectory& trajectory, const SynthesizeOptions& options) {
  SynthesizeResult result;
  const Domain domain = options.domain_kind == DomainKind::kPaper
                            ? PaperDomain(nominal, trajectory)
                            : TubeDomain(nominal, box, trajectory, options.tube);
  Say(options, "domain: " + std::string(options.domain_kind == DomainKind::kPaper ? "paper state box"
                                                                                 : "trajectory tube") +
                   ", " + std::to_string(domain.size()) + " box(es)");
  const NominalPart part = ComputeNominalPart(nominal, domain, options);
  std::map<double, FractionCheck> checks;
  auto check = [&](double fraction) -> const FractionCheck& {
    auto it = checks.find(fraction);
    if (it == checks.end())
      it = checks.emplace(fraction, CheckFraction(nominal, box, fraction, domain, part, options)).first;
    return it->second;
  };
  result.full_box_feasible = check(1.0).feasible;
  double rho = 1.0;
  std::ostringstream message;
  if (!result.full_box_feasible) {
    message << "No gains satisfy eq. 18 (margin " << options.search.condition_margin
            << ") with |u| <= " << options.search.u_max_V << " V over the full box. ";
    rho = LargestFeasibleFraction([&](double f) { return check(f).feasible; },
                                  options.fraction_tolerance);
    if (rho < 0.0) {
      double min_U = part.U.front();
      for (double u : part.U) min_U = std::min(min_U, u);
      message << "None exist for any fraction of the box either: even on the nominal model the "
                 "law needs up to "
              << min_U << " V (certified bound, best lambda of the grid) just to cancel A0 on "
              << "this domain, before any twisting effort. Shrink the domain (--domain tube, "
                 "smaller margins, a slower trajectory) or raise u_max.";
      result.message = message.str();
      result.box_fraction = 0.0;
      return result;
    }
    message << "The largest fraction of the box with gains is rho = " << rho << " (bisection to "
            << options.fraction_tolerance << "). ";
  }
  result.box_fraction = rho;
  const FractionCheck& chosen = check(rho);
  result.search = SearchGains(chosen.model, options.search);
  Say(options, "gain search (" + std::string(options.search.solver == Solver::kIpopt ? "ipopt" : "nlopt") +
                   "): " + result.search.status);

  model::ControllerSettings settings;
  settings.alpha_m = result.search.alpha_m;
  settings.alpha_M = result.search.alpha_M;
  settings.lambda_per_s = result.search.lambda_per_s;
  settings.sample_time_s = options.search.sample_time_s;
  settings.u_max_V = options.search.u_max_V;
  Say(options, "certifying the chosen gains at lambda = " + std::to_string(settings.lambda_per_s));
  Certificate cert = Certify(nominal, box, rho, domain, settings, options.bounds);
  if (!cert.holds) {
    // The direct bound at this lambda may exceed the chord model by up to the gap: re-tune the
    // alphas on it (same margin) and certify again.
    MinimalAlphas(cert.bounds.C.upper, cert.bounds.K_m.lower, cert.bounds.K_M.upper,
                  options.search.condition_margin, &settings.alpha_m, &settings.alpha_M);
    cert = Certify(nominal, box, rho, domain, settings, options.bounds);
  }
  result.certificate = cert;
  result.found = cert.holds;
  result.gains.controller = settings;
  result.gains.model = nominal;
  result.gains.certificate = ToJson(cert, nominal);
  // The bounds depend on the reference's derivatives: validate reruns the same trajectory.
  result.gains.certificate["details"]["trajectory"] = model::ToJson(trajectory);
  result.gains.certificate["binds"] = model::BindingJson(result.gains);  // what it was computed for
  if (cert.holds) {
    message << "Certified gains for box fraction " << rho << ": alpha_m = " << settings.alpha_m
            << ", alpha_M = " << settings.alpha_M << " m/s^3, lambda = " << settings.lambda_per_s
            << " 1/s.";
  } else {
    message << "The chosen gains did not survive direct certification (u_peak " << cert.u_peak_V
            << " V); nothing certified.";
  }
  result.message = message.str();
  return result;
}

}  // namespace pneumo::synthesize
