// pneumo check-gains: certified margins of eq. 18 and saturation for any gains file.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "stage_commands.hpp"
#include "threads.hpp"
#include "verdicts.hpp"
#include "pneumo/model/binding.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/validation_block.hpp"
#include "pneumo/synthesize/synthesize.hpp"
#include "pneumo/tune/proof.hpp"

namespace pneumo::apps {

int RunCheckGains(const CheckGainsArgs& a) {
  const model::Gains gains = model::ReadGains(a.gains_path);
  const std::optional<model::CertificateBlock> cert = model::CertificateOf(gains, a.gains_path);
  // The box: --box, else the certificate's, else Table I. The box fraction: the certificate's,
  // else the whole box. The domain: the certificate's, else --domain around the trajectory the
  // gains were validated on (else the paper's): the tube of their own closed loops, as tune's
  // proof, or the paper's state box.
  model::UncertaintyBox box;
  if (!a.box_path.empty())
    box = model::ReadBox(a.box_path);
  else if (cert)
    box = cert->box;
  const double fraction = cert ? cert->box_fraction : 1.0;
  const auto validation = model::ValidationOf(gains, a.gains_path);
  const model::Trajectory trajectory = validation && validation->trajectory
                                           ? *validation->trajectory
                                           : model::PaperTrajectory(gains.model.geometry.stroke_m);
  const synthesize::Domain domain =
      cert ? synthesize::DomainFromJson(cert->domain, a.gains_path, "/certificate/domain")
           : tune::ProofDomain(a.domain == "paper" ? synthesize::DomainKind::kPaper : synthesize::DomainKind::kTube,
                               gains.model, box, trajectory, gains.controller);
  // A block computed for other gains (edited after checking) describes nothing in this file.
  const std::vector<std::string> stale = StaleBlocks(gains, a.gains_path);
  const bool fresh = stale.empty();
  synthesize::BoundsOptions options;
  options.threads = ThreadsOrAllCores(a.threads);
  const model::ControllerSettings& g = gains.controller;
  const synthesize::Certificate c =
      synthesize::Certify(gains.model, box, fraction, domain, g, options);
  if (a.json) {
    nlohmann::json block = synthesize::ToJson(c, gains.model);
    block["binds"] = model::BindingJson(gains);
    std::cout << block.dump() << "\n";
    for (const std::string& s : stale) std::cerr << "pneumo check-gains: STALE: " << s << "\n";
    return c.holds && fresh ? 0 : 1;
  }
  std::printf("gains alpha_m %.6g, alpha_M %.6g m/s^3, lambda %.6g 1/s, u_max %.3g V\n", g.alpha_m,
              g.alpha_M, g.lambda_per_s, g.u_max_V);
  std::printf("domain: %s, %zu box(es); box fraction %.4g\n",
              cert                   ? "the certificate's"
              : a.domain == "paper"  ? "the paper's state box"
              : validation && validation->trajectory ? "the tube around the validated trajectory"
                                                     : "the tube around the paper's trajectory",
              domain.size(), fraction);
  const synthesize::CertifiedBounds& b = c.bounds;
  std::printf("  C   <= %.6g (reached %.6g)   K_m >= %.6g (reached %.6g)   K_M <= %.6g (reached %.6g)\n",
              b.C.upper, b.C.lower, b.K_m.lower, b.K_m.upper, b.K_M.upper, b.K_M.lower);
  auto verdict = [](bool ok) { return ok ? "ok" : "FAILS"; };
  std::printf("  K_m alpha_m - C                       = %12.6g  (> 0)       %s\n",
              c.alpha_m_Km_minus_C, verdict(c.alpha_m_Km_minus_C > 0));
  std::printf("  (K_m alpha_M - C) - (K_M alpha_m + C) = %12.6g  (> 0)       %s\n",
              c.twisting_margin, verdict(c.twisting_margin > 0));
  std::printf("  u_peak                                = %12.6g V (<= %.3g V) %s\n", c.u_peak_V,
              g.u_max_V, verdict(c.u_peak_V <= g.u_max_V));
  if (c.alpha_m_Km_minus_C <= 0)
    std::printf("  -> alpha_m must exceed C / K_m = %.6g m/s^3.\n", b.C.upper / b.K_m.lower);
  if (c.twisting_margin <= 0)
    std::printf("  -> alpha_M must exceed (K_M alpha_m + 2 C) / K_m = %.6g m/s^3.\n",
                (b.K_M.upper * g.alpha_m + 2 * b.C.upper) / b.K_m.lower);
  if (c.u_peak_V > g.u_max_V)
    std::printf("  -> the law u = (v_c - A0) / B0 asks up to %.6g V: B0 (m/s^3 per V) falls to %.4g\n"
                "     on this domain, so |v_c| = alpha_M = %.6g alone needs alpha_M / B0 = %.6g V,\n"
                "     %.3g times u_max. The output would sit on the clip: eq. 18 then says nothing.\n",
                c.u_peak_V, c.min_B0, g.alpha_M, g.alpha_M / c.min_B0, c.u_peak_V / g.u_max_V);
  std::printf("%s\n", c.holds ? "the conditions hold: gains certified on this domain and box"
                              : "the conditions do NOT hold");
  std::printf("what %s says:\n", a.gains_path.c_str());
  PrintProvenAndShown(gains, a.gains_path, "  ");
  if (!fresh) std::printf("the file's certificate or validation is STALE: check and validate the gains again\n");
  return c.holds && fresh ? 0 : 1;
}

Command AddCheckGainsCommand(CLI::App* app) {
  auto args = std::make_shared<CheckGainsArgs>();
  CLI::App* cmd = app->add_subcommand(
      "check-gains",
      "Recompute certified C, K_m, K_M for a gains file (its certificate's domain and box, or\n"
      "--domain and Table I) and print the margins of eq. 18 and the peak input.\n"
      "Exit 0 only if the conditions hold and the file's certificate and validation still bind its\n"
      "gains (not edited since), 1 if not. Example:\n"
      "  pneumo check-gains data/gains_paper.json --box data/box_table1.json");
  cmd->add_option("gains", args->gains_path, "pneumo.gains/1 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--box", args->box_path, "pneumo.box/1 file (default: the certificate's, or Table I)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", args->domain,
                  "domain for a file without a certificate: tube (around the trajectory the gains were "
                  "validated on, else the paper's) or paper (the paper's state box)")
      ->check(CLI::IsMember({"paper", "tube"}));
  cmd->add_option("--threads", args->threads,
                  "threads of the branch and bound (0: all cores; the last digits differ with the count)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--json", args->json, "print the recomputed certificate block as JSON");
  return {cmd, [args] { return RunCheckGains(*args); }};
}

}  // namespace pneumo::apps
