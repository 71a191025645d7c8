// pneumo tune: gains chosen by robust simulation against the spec over the whole box and the
// operating envelope; then the proof (eq. 18) computed for them and the full Monte Carlo
// validation, both written into the gains file and never merged into one word.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_checks.hpp"
#include "commands.hpp"
#include "input_checks.hpp"
#include "process_group.hpp"
#include "stage_commands.hpp"
#include "verdicts.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/binding.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/rig/rig_params.hpp"
#include "pneumo/synthesize/synthesize.hpp"
#include "pneumo/tune/envelope.hpp"
#include "pneumo/tune/proof.hpp"
#include "pneumo/tune/tune.hpp"
#include "pneumo/validate/validation.hpp"
#include "pneumo/validate/validation_json.hpp"

namespace pneumo::apps {
namespace {

int Threads(int requested) {
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

nlohmann::json ProofJson(const tune::Proof& proof, const model::Model& nominal,
                         const model::Trajectory& trajectory, const std::string& domain) {
  nlohmann::json c = synthesize::ToJson(proof.certificate, nominal);
  c["box_fraction"] = proof.box_fraction;
  c["holds"] = proof.holds;
  c["details"]["trajectory"] = model::ToJson(trajectory);
  c["details"]["origin"] =
      "computed by pneumo tune for gains chosen by simulation: the largest fraction of the box "
      "(bisection to 0.01, " + std::to_string(proof.certifications) + " certifications) on which "
      "eq. 18 and |u| <= u_max hold with certified bounds over the " + domain + " domain";
  c["details"]["assumptions_in_words"] =
      "Convergence is proven for the continuous-time law on the model of eq. 1-4 with the "
      "sliding dynamics of eq. 14, over the domain's boxes only, for a dry friction whose rate "
      "|dF_f/dt| is bounded by box_fraction x dry_friction_rate_N_per_s (the box's: identify "
      "derives it from the friction the logs show, with the 99 % |a|, so a bound on nearly all "
      "of the logged motion rather than a supremum; a hand-made box's is what its author "
      "assumed). It says nothing of the sampled plant (4 ms zero-order hold), "
      "sticking friction, sensor noise or valve lag: that is what the validation block shows.";
  return c;
}

nlohmann::json RoundsJson(const tune::TuneResult& r) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const tune::Round& k : r.rounds)
    rounds.push_back({{"alpha_m", k.gains.alpha_m}, {"alpha_M", k.gains.alpha_M},
                      {"lambda_per_s", k.gains.lambda_per_s}, {"objective", k.objective},
                      {"scenarios", k.scenarios}, {"falsifier_objective", k.falsifier_score},
                      {"falsifier_factors", validate::FactorsJson(k.falsifier_point)},
                      {"added", k.added}, {"simulations", k.simulations},
                      {"noise_replicates", {{"runs", k.replicates}, {"breaking", k.replicates_breaking},
                                            {"added", k.replicates_added},
                                            {"worst_objective", k.replicate_score}}}});
  return rounds;
}

}  // namespace

std::string TuneCommandLine(const TuneArgs& a) {
  std::string c = "pneumo tune " + a.model_path + " --box " + a.box_path;
  const auto flag = [&c](const char* name, const std::string& value) {
    if (!value.empty()) c += std::string(" ") + name + " " + value;
  };
  flag("--trajectory", a.trajectory_path);
  flag("--spec", a.spec_path);
  flag("--mass-range", a.mass_range);
  flag("--start", a.start_path);
  flag("--rig", a.rig_path);
  c += " --plant " + a.plant + " --domain " + a.domain + " --budget " + std::to_string(a.budget) +
       " --noise-draws " + std::to_string(a.noise_draws) +
       " --noise-joins " + std::to_string(a.noise_joins) +
       " --runs " + std::to_string(a.runs) + " --seed " + std::to_string(a.seed);
  char numbers[80];
  std::snprintf(numbers, sizeof numbers, " --sample-time %.9g --u-max %.9g", a.sample_time_s, a.u_max_V);
  return c + numbers + " -o " + a.output_path;
}

int RunTune(const TuneArgs& a) {
  // Every input read and every output checked before any simulation.
  CheckOutputsApart({{a.model_path, "the model file"},
                     {a.box_path, "the --box file"},
                     {a.trajectory_path, "the --trajectory file"},
                     {a.spec_path, "the --spec file"},
                     {a.start_path, "the --start gains file"},
                     {a.rig_path, "the --rig file"}},
                    {{a.output_path, "--output"}});
  model::Model nominal = model::ReadModel(a.model_path);
  model::UncertaintyBox box = model::ReadBox(a.box_path);
  const model::UncertaintyBox identified_box = box;
  const double identified_mass_kg = nominal.mechanics.mass_kg;  // the box is relative to it
  const model::Trajectory trajectory = a.trajectory_path.empty()
                                           ? model::PaperTrajectory(nominal.geometry.stroke_m)
                                           : model::ReadTrajectory(a.trajectory_path);
  const validate::Spec spec = a.spec_path.empty() ? validate::DefaultSpec() : validate::ReadSpec(a.spec_path);
  std::optional<model::ControllerSettings> start;
  if (!a.start_path.empty()) start = model::ReadGains(a.start_path).controller;
  const rig::RigParams rig = a.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(a.rig_path);
  if (!a.trajectory_path.empty())
    CheckTrajectoryFits(trajectory, a.trajectory_path, nominal, a.model_path, a.plant == "rig" ? &rig : nullptr);
  model::CheckWritable(a.output_path);  // before minutes of work, not after
  std::optional<tune::MassRange> envelope;
  if (!a.mass_range.empty()) {
    envelope = tune::ParseMassRange(a.mass_range);
    tune::WidenMass(*envelope, &nominal, &box);
  }
  const int threads = Threads(a.threads);

  validate::Scenario base;
  base.gains.model = nominal;
  base.gains.controller.sample_time_s = a.sample_time_s;
  base.gains.controller.u_max_V = a.u_max_V;
  base.trajectory = trajectory;
  base.box = box;
  base.plant = a.plant == "rig" ? validate::PlantKind::kRig : validate::PlantKind::kModel;
  base.rig = rig;

  tune::TuneOptions o;
  o.spec = spec;
  o.seed = a.seed;
  o.threads = threads;
  o.budget = a.budget;
  o.noise_draws_per_plant = a.noise_draws;
  o.noise_joins = a.noise_joins;
  if (start) {
    start->sample_time_s = a.sample_time_s;
    start->u_max_V = a.u_max_V;
    o.start = start;
  }
  o.progress = [](const std::string& line) { std::cerr << "tune: " << line << std::endl; };
  o.distribution = ProcessDistribution();
  const tune::MassRange masses = tune::BoxMassRange(nominal, box);
  const std::size_t plants = 1 + validate::kCornerCount + o.lhs_scenarios;
  char draws[80] = "";
  if (o.noise_draws_per_plant > 1)
    std::snprintf(draws, sizeof draws, " (%zu plants x %zu noise draws)", plants, o.noise_draws_per_plant);
  std::fprintf(stderr, "tune: %s plant, true mass %.1f-%.1f kg%s, %zu scenarios to start%s, budget %zu "
               "simulations, %d threads\n",
               a.plant.c_str(), masses.lo_kg, masses.hi_kg, envelope ? " (with --mass-range)" : "",
               plants * o.noise_draws_per_plant, draws, o.budget, threads);
  const tune::TuneResult t = tune::Tune(base, o);
  const model::ControllerSettings& g = t.gains;

  // The proof, for these gains, over the same (widened) box.
  synthesize::BoundsOptions bo;
  bo.threads = threads;
  const synthesize::Domain domain = tune::ProofDomain(
      a.domain == "paper" ? synthesize::DomainKind::kPaper : synthesize::DomainKind::kTube, nominal,
      box, trajectory, g);
  const tune::Proof proof = tune::LargestProvenFraction(nominal, box, domain, g, bo);

  // What is shown: the full Monte Carlo over the whole box, as validate runs it.
  validate::Scenario final_scenario = base;
  final_scenario.gains.controller = g;
  validate::ValidationOptions vo;
  vo.sampling = {a.runs, a.seed, validate::SamplingMethod::kLatinHypercube, true};
  vo.threads = threads;
  vo.distribution = ProcessDistribution();
  const validate::ValidationResult v = validate::Validate(final_scenario, spec, vo);
  const std::string box_source = "--box " + a.box_path + (envelope ? " with --mass-range " + a.mass_range : "");
  // When the spec is not met everywhere: the worst run, the rule that binds there, and the
  // largest box fraction on which the gains do pass.
  nlohmann::json failure = nullptr;
  if (!v.verdict.pass) {
    std::size_t worst = 0;
    validate::WorstExcess we{-1.0, 0};
    for (std::size_t i = 0; i < v.monte_carlo.runs.size(); ++i) {
      const validate::WorstExcess e = validate::WorstRuleExcess(spec, v.monte_carlo.runs[i].result);
      if (e.excess > we.excess) we = e, worst = i;
    }
    const tune::PassingFraction pf = tune::LargestPassingFraction(final_scenario, spec, vo);
    failure = {{"passing_box_fraction", pf.box_fraction},
               {"binding_rule", spec.rules[we.rule_index].name},
               {"worst_excess", we.excess},
               {"worst_run", validate::RunToJson(v.scenario, spec, v.monte_carlo.runs[worst])}};
  }

  model::Gains gains;
  gains.controller = g;
  gains.model = nominal;
  gains.certificate = ProofJson(proof, nominal, trajectory, a.domain);
  gains.validation = validate::ValidationBlock(v, spec, box_source);  // binds v's gains: these
  gains.certificate["binds"] = model::BindingJson(gains);
  gains.tuning = {
      {"tool", std::string("pneumo tune ") + PNEUMO_VERSION},
      {"command", a.command_line},
      {"method", "NLopt GN_DIRECT_L then LN_SBPLX on (ln alpha_m, ln alpha_M/alpha_m, ln lambda), "
                 "minimizing the worst normalized spec excess over the scenario set; cutting "
                 "planes from the falsifier (GN_CRS2_LM then LN_SBPLX over the box)"},
      {"objective", t.final.objective},
      {"binding_rule", spec.rules[t.final.binding_rule].name},
      {"scenarios", t.scenarios.size()},
      {"rounds", RoundsJson(t)},
      {"simulations", t.simulations},
      {"evaluations", t.evaluations},
      {"stop_reason", t.stop_reason},
      {"plant", a.plant},
      {"seed", a.seed},
      {"envelope",
       {{"mass_range_kg", envelope ? tune::ToJson(*envelope) : nlohmann::json(nullptr)},
        {"true_mass_range_kg", tune::ToJson(masses)},
        {"identified_box", model::ToJson(identified_box)},
        {"identified_mass_kg", identified_mass_kg},
        {"nominal_mass_kg", nominal.mechanics.mass_kg},
        {"box", model::ToJson(box)},
        {"trajectory", model::ToJson(trajectory)}}}};
  if (t.start_objective) gains.tuning["start_objective"] = *t.start_objective;
  if (!failure.is_null()) gains.tuning["failure"] = failure;
  if (IsLeader()) model::WriteGains(a.output_path, gains);  // under mpirun, rank 0 writes

  if (a.json) {
    std::cout << nlohmann::json{{"output", a.output_path},
                                {"controller", {{"alpha_m", g.alpha_m}, {"alpha_M", g.alpha_M},
                                                {"lambda_per_s", g.lambda_per_s}}},
                                {"objective", t.final.objective},
                                {"proven_box_fraction", proof.box_fraction},
                                {"proof_holds", proof.holds},
                                {"validation_passed", v.verdict.pass},
                                {"validation_runs", v.verdict.runs},
                                {"validation_failures", v.verdict.failures},
                                {"tuning", gains.tuning}}
                     .dump()
              << "\n";
  } else {
    std::printf("tuned: alpha_m %.4g, alpha_M %.4g m/s^3, lambda %.4g 1/s: worst normalized excess "
                "%.3f over %zu scenarios (binding rule %s); %zu rounds, %zu simulations, %.1f s\n",
                g.alpha_m, g.alpha_M, g.lambda_per_s, t.final.objective, t.scenarios.size(),
                spec.rules[t.final.binding_rule].name.c_str(), t.rounds.size(), t.simulations,
                t.wall_time_s);
    std::printf("stopped: %s\n", t.stop_reason.c_str());
    if (t.start_objective) std::printf("start (--start): worst normalized excess %.3f\n", *t.start_objective);
    PrintProvenAndShown(gains, a.output_path);
    if (!failure.is_null()) {
      const nlohmann::json& w = failure.at("worst_run");
      std::printf("no tuned gains pass over the whole box: they pass on %.3g of it (bisection); the "
                  "rule that binds is %s, at sample %zu (true mass %.2f kg, factors %s): excess %.3f, "
                  "metrics %s\n",
                  failure.at("passing_box_fraction").get<double>(),
                  failure.at("binding_rule").get<std::string>().c_str(), w.at("index").get<std::size_t>(),
                  w.at("mass_kg").get<double>(), w.at("factors").dump().c_str(),
                  failure.at("worst_excess").get<double>(), w.at("metrics").dump().c_str());
    }
    std::printf("wrote %s\n", a.output_path.c_str());
  }
  return v.verdict.pass ? 0 : 1;
}

Command AddTuneCommand(CLI::App* app) {
  auto a = std::make_shared<TuneArgs>();
  CLI::App* cmd = app->add_subcommand(
      "tune",
      "Gains that work: alpha_m, alpha_M, lambda chosen by robust closed-loop simulation against\n"
      "the spec over the box's nominal, corners, Latin-hypercube samples and the falsifier's finds\n"
      "(NLopt DIRECT-L then Subplex on log-scaled gains). Then the largest box fraction on which\n"
      "eq. 18 proves convergence for them, and the full Monte Carlo validation over the whole box,\n"
      "both written into the gains file. Exit 0 when the validation passes, 1 when not. Example:\n"
      "  pneumo tune data/identified_model.json --box data/identified_box.json \\\n"
      "      --trajectory data/trajectory_gentle.json"
      " --mass-range 15:50 -o gains.json");
  cmd->add_option("model", a->model_path, "pneumo.model/1 nominal model")->required()->check(CLI::ExistingFile);
  cmd->add_option("--box", a->box_path, "pneumo.box/1 uncertainty box (e.g. identify's --box-out)")
      ->required()->check(CLI::ExistingFile);
  cmd->add_option("--trajectory", a->trajectory_path, "pneumo.trajectory/1 operating trajectory (default: the paper's)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--spec", a->spec_path, "pneumo.spec/1 (default: data/spec_default.json's)")->check(CLI::ExistingFile);
  cmd->add_option("--plant", a->plant, "plant of the scenarios and the validation")
      ->check(CLI::IsMember({"model", "rig"}))->capture_default_str();
  cmd->add_option("--rig", a->rig_path, "pneumo.rig/1 for --plant rig")->check(CLI::ExistingFile);
  cmd->add_option("--mass-range", a->mass_range, "payload envelope LO:HI in kg: widens the box's mass bound");
  cmd->add_option("--start", a->start_path, "pneumo.gains/1 whose gains are evaluated first")->check(CLI::ExistingFile);
  cmd->add_option("--budget", a->budget, "closed-loop simulations of the search and the falsifier")->check(NotNegative())
      ->check(CLI::Range(std::size_t{1}, std::size_t{100000000}))->capture_default_str();
  cmd->add_option("--noise-draws", a->noise_draws, "sensor seeds per plant of the scenario set (1: one draw per plant)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{64}))->capture_default_str();
  cmd->add_option("--noise-joins", a->noise_joins,
                  "per round, the worst sensor-noise draws that break the spec join the scenario set (0: measured only)")
      ->check(NotNegative())->check(CLI::Range(std::size_t{0}, std::size_t{1000}))->capture_default_str();
  cmd->add_option("--runs", a->runs, "random runs of the final validation (plus nominal and corners)")->check(NotNegative())
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000000}))->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of the scenarios, the falsifier and the validation")->check(NotNegative())->capture_default_str();
  cmd->add_option("--threads", a->threads, "threads (0: all cores); results do not depend on it")
      ->check(CLI::Range(0, 256))->capture_default_str();
  cmd->add_option("--domain", a->domain, "domain of the proof: tube (around the trajectory) or paper")
      ->check(CLI::IsMember({"paper", "tube"}))->capture_default_str();
  cmd->add_option("--sample-time", a->sample_time_s, "controller sample time [s]")->check(Finite())
      ->check(CLI::Range(1e-4, 0.1))->capture_default_str();
  cmd->add_option("--u-max", a->u_max_V, "input limit [V]")->check(Finite())->check(CLI::Range(0.1, 100.0))->capture_default_str();
  cmd->add_flag("--json", a->json, "print one JSON object instead of text");
  cmd->add_option("-o,--output", a->output_path, "pneumo.gains/1 to write")->required();
  return {cmd, [a] {
            a->command_line = TuneCommandLine(*a);
            return RunTune(*a);
          }};
}

}  // namespace pneumo::apps
