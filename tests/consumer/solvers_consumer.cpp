// A user's program on the components that link the solvers (identify: Ceres; validate and tune:
// NLopt; tune brings synthesize: NLopt and Ipopt): the held-out sample log's fit by the shipped
// identified model, and the shipped spec. Exits 1 naming the first check that fails.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "pneumo/identify/identify.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/validate/spec.hpp"

namespace {

int failures = 0;

void Check(bool ok, const std::string& what) {
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok) ++failures;
}

// Rows of a pneumo.log/1 file counted as text: every line but the '#' metadata and the header.
std::size_t DataRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::size_t rows = 0;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    ++rows;
  }
  return rows;
}

}  // namespace

int main(int, char** argv) {
  namespace identify = pneumo::identify;
  namespace model = pneumo::model;
  const std::string data = DATA_DIR;
  try {
    identify::InitSolverLogging(argv[0]);
    const std::string log_path = data + "/logs/tracking_47kg_validation.csv";
    const identify::NamedLog held_out{log_path, model::ReadLog(log_path), ""};
    Check(held_out.log.t_s.size() == DataRows(log_path),
          "ReadLog: every data row of the held-out log");

    // The virtual rig recorded this log with a 47 kg carriage (its mass_kg line); the mass the
    // identified model's flows and frictions give by equation error must be that mass, to 5 %.
    const model::Model identified = model::ReadModel(data + "/identified_model.json");
    const identify::LogFit fit =
        identify::EvaluateFit(identified, held_out, std::nullopt, identify::IdentifyOptions{});
    Check(fit.samples == held_out.log.t_s.size(), "EvaluateFit: every sample");
    Check(std::abs(fit.mass_kg - 47.0) < 0.05 * 47.0,
          "EvaluateFit: mass " + std::to_string(fit.mass_kg) + " kg, the rig's 47 kg");

    // data/spec_default.json: five rules, max |e| <= 3 mm among them.
    const pneumo::validate::Spec spec = pneumo::validate::ReadSpec(data + "/spec_default.json");
    Check(spec.rules.size() == 5 && spec.rules[0].metric == "max_error_m" &&
              spec.rules[0].max == 0.003,
          "ReadSpec: spec_default.json's rules");
  } catch (const std::exception& e) {
    std::printf("FAILED: %s\n", e.what());
    return 1;
  }
  return failures == 0 ? 0 : 1;
}
