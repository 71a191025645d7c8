// synthesize and check_gains, with the options and the `--json` of `pneumo synthesize` and
// `pneumo check-gains` (the same library calls as apps/pneumo/{synthesize,check_gains}_command.cpp).
#include <iostream>
#include <string>

#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "input_checks.hpp"
#include "json_convert.hpp"
#include "threads.hpp"
#include "verdicts.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/binding.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/json_io.hpp"
#include "pneumo/synthesize/synthesize.hpp"
#include "pneumo/tune/proof.hpp"
#include "pneumo/model/validation_block.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

void CheckMember(const char* name, const std::string& value, const char* a, const char* b) {
  if (value != a && value != b)
    throw py::value_error(std::string(name) + " must be '" + a + "' or '" + b + "', found '" + value + "'");
}

py::dict Synthesize(const py::object& model_arg, const py::object& box_arg, const py::object& trajectory_arg,
                    const std::string& domain, const std::string& solver, const std::string& objective,
                    double u_max_V, double sample_time_s, double margin, double gap,
                    double pressure_margin_Pa, int threads, const py::object& output, bool verbose) {
  CheckMember("domain", domain, "paper", "tube");
  CheckMember("solver", solver, "nlopt", "ipopt");
  CheckMember("objective", objective, "accuracy", "effort");
  CheckRange("u_max_V", u_max_V, 1e-3, 1000.0);
  CheckRange("sample_time_s", sample_time_s, 1e-4, 1.0);
  CheckRange("margin", margin, 0.0, 1e3);
  CheckRange("gap", gap, 1e-6, 0.5);
  CheckRange("pressure_margin_Pa", pressure_margin_Pa, 0.0, 1e7);
  CheckRange("threads", threads, 0, 256);
  const model::Model nominal = ModelArg(model_arg, "model");
  const model::UncertaintyBox box = box_arg.is_none() ? model::UncertaintyBox{} : BoxArg(box_arg, "box");
  const model::Trajectory trajectory = trajectory_arg.is_none()
                                           ? model::PaperTrajectory(nominal.geometry.stroke_m)
                                           : TrajectoryArg(trajectory_arg, "trajectory");
  if (!trajectory_arg.is_none())
    apps::CheckTrajectoryFits(trajectory, NameOf(trajectory_arg, "trajectory"), nominal, NameOf(model_arg, "model"));
  const std::string output_path = output.is_none() ? "" : PathOf(output);
  if (!output_path.empty()) model::CheckWritable(output_path);
  synthesize::SynthesizeOptions o;
  o.domain_kind = domain == "tube" ? synthesize::DomainKind::kTube : synthesize::DomainKind::kPaper;
  o.tube.pressure_margin_Pa = pressure_margin_Pa;
  o.tube.sample_time_s = sample_time_s;
  o.tube.u_max_V = u_max_V;
  o.search.solver = solver == "ipopt" ? synthesize::Solver::kIpopt : synthesize::Solver::kNlopt;
  o.search.objective = objective == "effort" ? synthesize::Objective::kEffort : synthesize::Objective::kAccuracy;
  o.search.condition_margin = margin;
  o.search.sample_time_s = sample_time_s;
  o.search.u_max_V = u_max_V;
  o.bounds.gap_tolerance = gap;
  o.bounds.threads = apps::ThreadsOrAllCores(threads);
  if (verbose) o.progress = [](const std::string& line) { std::cerr << "synthesize: " << line << std::endl; };

  synthesize::SynthesizeResult r;
  {
    py::gil_scoped_release release;
    r = synthesize::Synthesize(nominal, box, trajectory, o);
    if (r.found && !output_path.empty()) model::WriteGains(output_path, r.gains);
  }
  // `pneumo synthesize --json` (built as there), and the gains themselves.
  nlohmann::json j;
  j["found"] = r.found;
  j["full_box_feasible"] = r.full_box_feasible;
  j["box_fraction"] = r.box_fraction;
  j["message"] = r.message;
  if (r.found) {
    if (!output_path.empty()) j["output"] = output_path;
    j["controller"] = {{"alpha_m", r.gains.controller.alpha_m},
                       {"alpha_M", r.gains.controller.alpha_M},
                       {"lambda_per_s", r.gains.controller.lambda_per_s}};
    j["certificate"] = r.gains.certificate;
    j["solver"] = {{"status", r.search.status}, {"iterations", r.search.iterations}};
    j["gains"] = model::ToJson(r.gains);
  }
  return ToPython(j);
}

py::dict CheckGains(const py::object& gains_arg, const py::object& box_arg,
                    const std::string& domain_name, int threads) {
  CheckRange("threads", threads, 0, 256);
  CheckMember("domain", domain_name, "paper", "tube");
  const std::string name = NameOf(gains_arg, "gains");
  const model::Gains gains = GainsArg(gains_arg, "gains");
  const std::optional<model::CertificateBlock> cert = model::CertificateOf(gains, name);
  // The box: box=, else the certificate's, else Table I; its fraction and domain the
  // certificate's, else the whole box and `domain` around the validated trajectory (as the CLI).
  model::UncertaintyBox box;
  if (!box_arg.is_none())
    box = BoxArg(box_arg, "box");
  else if (cert)
    box = cert->box;
  const double fraction = cert ? cert->box_fraction : 1.0;
  const auto validation = model::ValidationOf(gains, name);
  const model::Trajectory trajectory = validation && validation->trajectory
                                           ? *validation->trajectory
                                           : model::PaperTrajectory(gains.model.geometry.stroke_m);
  const synthesize::Domain domain =
      cert ? synthesize::DomainFromJson(cert->domain, name, "/certificate/domain")
           : tune::ProofDomain(domain_name == "paper" ? synthesize::DomainKind::kPaper
                                                      : synthesize::DomainKind::kTube,
                               gains.model, box, trajectory, gains.controller);
  const std::vector<std::string> stale = apps::StaleBlocks(gains, name);
  synthesize::BoundsOptions options;
  options.threads = apps::ThreadsOrAllCores(threads);
  synthesize::Certificate c;
  {
    py::gil_scoped_release release;
    c = synthesize::Certify(gains.model, box, fraction, domain, gains.controller, options);
  }
  nlohmann::json block = synthesize::ToJson(c, gains.model);
  block["binds"] = model::BindingJson(gains);
  block["stale"] = stale;
  block["ok"] = c.holds && stale.empty();
  return ToPython(block);
}

}  // namespace

void RegisterSynthesize(py::module_& m) {
  m.def("synthesize", &Synthesize, py::arg("model"), py::kw_only(), py::arg("box") = py::none(),
        py::arg("trajectory") = py::none(), py::arg("domain") = "tube", py::arg("solver") = "nlopt",
        py::arg("objective") = "accuracy", py::arg("u_max_V") = 10.0, py::arg("sample_time_s") = 0.004,
        py::arg("margin") = 0.10, py::arg("gap") = 0.05, py::arg("pressure_margin_Pa") = 0.3e5,
        py::arg("threads") = 2, py::arg("output") = py::none(), py::arg("verbose") = false,
        R"(Certified C, K_m, K_M over a domain and a box, then gains meeting eq. 18, as
`pneumo synthesize` (its flags as keywords, its defaults; box default Table I, trajectory default
the paper's; output: also write the gains file; verbose: progress on stderr).

Returns `pneumo synthesize --json`'s dict (found, full_box_feasible, box_fraction, message;
when found: controller, certificate, solver and "gains", the pneumo.gains/1 dict).)");
  m.def("check_gains", &CheckGains, py::arg("gains"), py::kw_only(), py::arg("box") = py::none(),
        py::arg("domain") = "tube",
        py::arg("threads") = 2,
        R"(Recomputes the certified bounds of a gains file (path or dict), as `pneumo check-gains`.

Returns `pneumo check-gains --json`'s certificate block (with "binds" and "holds"), plus "stale"
(the blocks that no longer bind the gains, which the CLI prints on stderr) and "ok" (the CLI's
exit 0: the conditions hold and nothing is stale).)");
}

}  // namespace pneumo::python
