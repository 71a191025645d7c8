// pneumo synthesize: certified bounds C, K_m, K_M over domain x box, then gains meeting eq. 18.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "stage_commands.hpp"
#include "threads.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::apps {
namespace {

void PrintBounds(const synthesize::Certificate& c) {
  const synthesize::CertifiedBounds& b = c.bounds;
  std::printf("  C    certified <= %.6g   reached %.6g   (gap %.1f %%)\n", b.C.upper, b.C.lower,
              100 * b.C.relative_gap());
  std::printf("  K_m  certified >= %.6g   reached %.6g\n", b.K_m.lower, b.K_m.upper);
  std::printf("  K_M  certified <= %.6g   reached %.6g\n", b.K_M.upper, b.K_M.lower);
  std::printf("  u_peak certified <= %.6g V  reached %.6g V  (u_max %.3g V)\n", c.u_peak.upper,
              c.u_peak.lower, c.u_max_V);
}

}  // namespace

int RunSynthesize(const SynthesizeArgs& a) {
  CheckOutputsApart({{a.model_path, "the model file"},
                     {a.box_path, "the --box file"},
                     {a.trajectory_path, "the --trajectory file"}},
                    {{a.output_path, "--output"}});
  const model::Model nominal = model::ReadModel(a.model_path);
  const model::UncertaintyBox box =
      a.box_path.empty() ? model::UncertaintyBox{} : model::ReadBox(a.box_path);
  const model::Trajectory trajectory = a.trajectory_path.empty()
                                           ? model::PaperTrajectory(nominal.geometry.stroke_m)
                                           : model::ReadTrajectory(a.trajectory_path);
  if (!a.trajectory_path.empty())
    CheckTrajectoryFits(trajectory, a.trajectory_path, nominal, a.model_path);
  CheckOutput("--output", a.output_path);  // before the branch and bound, not after
  synthesize::SynthesizeOptions o;
  o.domain_kind = a.domain == "tube" ? synthesize::DomainKind::kTube : synthesize::DomainKind::kPaper;
  o.tube.pressure_margin_Pa = a.pressure_margin_Pa;
  o.tube.sample_time_s = a.sample_time_s;
  o.tube.u_max_V = a.u_max_V;
  o.search.solver = a.solver == "ipopt" ? synthesize::Solver::kIpopt : synthesize::Solver::kNlopt;
  o.search.objective =
      a.objective == "effort" ? synthesize::Objective::kEffort : synthesize::Objective::kAccuracy;
  o.search.condition_margin = a.margin;
  o.search.sample_time_s = a.sample_time_s;
  o.search.u_max_V = a.u_max_V;
  o.bounds.gap_tolerance = a.gap;
  o.bounds.threads = ThreadsOrAllCores(a.threads);
  if (a.progress)
    o.progress = [](const std::string& line) { std::cerr << "synthesize: " << line << std::endl; };

  const synthesize::SynthesizeResult r = synthesize::Synthesize(nominal, box, trajectory, o);
  if (r.found) model::WriteGains(a.output_path, r.gains);
  if (a.json) {
    nlohmann::json j;
    j["found"] = r.found;
    j["full_box_feasible"] = r.full_box_feasible;
    j["box_fraction"] = r.box_fraction;
    j["message"] = r.message;
    if (r.found) {
      j["output"] = a.output_path;
      j["controller"] = {{"alpha_m", r.gains.controller.alpha_m},
                         {"alpha_M", r.gains.controller.alpha_M},
                         {"lambda_per_s", r.gains.controller.lambda_per_s}};
      j["certificate"] = r.gains.certificate;
      j["solver"] = {{"status", r.search.status}, {"iterations", r.search.iterations}};
    }
    std::cout << j.dump() << "\n";
  } else {
    std::printf("%s\n", r.message.c_str());
    if (r.found) {
      std::printf("box fraction %.4g, domain %zu box(es), lambda %.4g 1/s\n", r.box_fraction,
                  r.certificate.domain.size(), r.certificate.bounds.lambda_per_s);
      PrintBounds(r.certificate);
      std::printf("  eq. 18: K_m alpha_m - C = %.6g, twisting margin = %.6g\n",
                  r.certificate.alpha_m_Km_minus_C, r.certificate.twisting_margin);
      std::printf("  objective (%s) %.6g; solver: %s\n", a.objective.c_str(), r.search.objective,
                  r.search.status.c_str());
      std::printf("wrote %s\n", a.output_path.c_str());
    }
  }
  return r.found ? 0 : 1;
}


Command AddSynthesizeCommand(CLI::App* app) {
  auto args = std::make_shared<SynthesizeArgs>();
  CLI::App* cmd = app->add_subcommand(
      "synthesize",
      "Certify C, K_m, K_M (eq. 16-17) over a domain and an uncertainty box with interval branch\n"
      "and bound, then choose alpha_m, alpha_M, lambda meeting eq. 18 and |u| <= u_max. When the\n"
      "full box has no gains, bisects the largest box fraction that has. Exit 0 when a gains file\n"
      "was written, 1 when no gains exist. Example:\n"
      "  pneumo synthesize data/nominal_model.json --box data/box_table1.json -o gains.json");
  cmd->add_option("model", args->model_path, "pneumo.model/1 file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--box", args->box_path, "pneumo.box/1 file (default: Table I)")->check(CLI::ExistingFile);
  cmd->add_option("--trajectory", args->trajectory_path, "pneumo.trajectory/1 file (default: the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", args->domain,
                  "tube: boxes around the trajectory (the states it visits); paper: the paper's state box "
                  "(section IV)")
      ->check(CLI::IsMember({"paper", "tube"}));
  cmd->add_option("--solver", args->solver, "gain search backend")->check(CLI::IsMember({"nlopt", "ipopt"}));
  cmd->add_option("--objective", args->objective,
                  "accuracy: (C + K_M alpha_M) tau^2 / lambda; effort: alpha_M")
      ->check(CLI::IsMember({"accuracy", "effort"}));
  // The ranges of a gains file's controller block (gains_json.cpp).
  cmd->add_option("--u-max", args->u_max_V, "valve input limit [V]")->check(Positive())
      ->check(FiniteRange(1e-3, 1000.0));
  cmd->add_option("--sample-time", args->sample_time_s, "controller sample time [s]")->check(Positive())
      ->check(FiniteRange(1e-4, 1.0));
  cmd->add_option("--margin", args->margin, "relative margin on both inequalities of eq. 18")->check(Finite())
      ->check(FiniteRange(0.0, 1e3));
  cmd->add_option("--gap", args->gap, "relative gap between certified and reached bounds")->check(Finite())
      ->check(CLI::Range(1e-6, 0.5));
  cmd->add_option("--pressure-margin", args->pressure_margin_Pa, "tube: pressure margin [Pa]")->check(Finite())
      ->check(FiniteRange(0.0, 1e7));
  cmd->add_option("--threads", args->threads,
                  "threads of the branch and bound (0: all cores; the last digits differ with the count)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--json", args->json, "print the result as one JSON object");
  cmd->add_option("-o,--output", args->output_path, "pneumo.gains/1 file to write")->required();
  return {cmd, [args] { return RunSynthesize(*args); }};
}

}  // namespace pneumo::apps
