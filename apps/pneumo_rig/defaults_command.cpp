// `pneumo-rig defaults`: writes the built-in rig parameters as a pneumo.rig/1 file to edit.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>

#include "pneumo/model/json_io.hpp"
#include "pneumo/rig/rig_params.hpp"

namespace pneumo::rig_cli {

void AddDefaultsCommand(CLI::App* app) {
  auto output_path = std::make_shared<std::string>();
  CLI::App* sub = app->add_subcommand(
      "defaults",
      "Write the built-in rig parameters (physics.md §10, mass 27 kg) as a pneumo.rig/1 JSON\n"
      "file. Every field of such a file is optional; an unknown key is an error.");
  sub->add_option("-o,--output", *output_path, "Output file (pneumo.rig/1 JSON)")->required();
  sub->footer("Example:\n  pneumo-rig defaults -o data/rig_default.json");
  sub->callback([output_path] {
    const rig::RigParams params = rig::DefaultRigParams();
    model::WriteJsonFile(*output_path, rig::ToJson(params));
    std::printf("pneumo-rig: wrote %s: the default rig (mass %g kg, supply %g Pa)\n",
                output_path->c_str(),
                params.mass_kg,
                params.supply_pressure_Pa);
  });
}

}  // namespace pneumo::rig_cli
