// `pneumo-rig nominal-model`: the rig's datasheet model, written as pneumo.model/1.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "pneumo/model/json_io.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig_cli {
namespace {

struct NominalModelArgs {
  std::string rig_path;
  std::string output_path;
};

void RunNominalModel(const NominalModelArgs& args) {
  const rig::RigParams params =
      args.rig_path.empty() ? rig::DefaultRigParams() : rig::ReadRigParams(args.rig_path);
  const model::Model m = rig::NominalModelOf(params);
  model::WriteModel(args.output_path, m);
  const auto error = [&](const char* chamber, const char* key) {
    return m.fit.at(chamber).at(key).get<double>() * 1e3;
  };
  std::printf(
      "pneumo-rig: wrote %s: mass %g kg, viscous %g N s/m, dry %g N, F_ext %.2f N; degree-5 fit "
      "on [1, 7] bar, max error phi %.4f/%.4f g/s, psi_pos %.4f/%.4f, psi_neg %.4f/%.4f g/s/V "
      "(P/N)\n",
      args.output_path.c_str(),
      m.mechanics.mass_kg,
      m.mechanics.viscous_N_s_per_m,
      m.mechanics.dry_friction_N,
      m.mechanics.external_force_N,
      error("P", "phi_max_abs_error_kg_per_s"),
      error("N", "phi_max_abs_error_kg_per_s"),
      error("P", "psi_pos_max_abs_error_kg_per_s_V"),
      error("N", "psi_pos_max_abs_error_kg_per_s_V"),
      error("P", "psi_neg_max_abs_error_kg_per_s_V"),
      error("N", "psi_neg_max_abs_error_kg_per_s_V"));
}

}  // namespace

void AddNominalModelCommand(CLI::App* app) {
  auto args = std::make_shared<NominalModelArgs>();
  CLI::App* sub = app->add_subcommand(
      "nominal-model",
      "Write the rig's 'datasheet' nominal model (pneumo.model/1): its geometry, gas, mass,\n"
      "viscous and Coulomb friction, F_ext = p_atm (S_P - S_N), and per chamber degree-5\n"
      "least-squares fits (p in bar, [1, 7] bar) of phi, psi_pos, psi_neg to its ISO 6358 valves.");
  sub->add_option("--rig", args->rig_path, "Rig parameters, pneumo.rig/1 JSON (default: built-in)")
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", args->output_path, "Output model (pneumo.model/1 JSON)")
      ->required();
  sub->footer(
      "Example:\n  pneumo-rig nominal-model --rig data/rig_default.json -o "
      "data/nominal_model.json");
  sub->callback([args] { RunNominalModel(*args); });
}

}  // namespace pneumo::rig_cli
