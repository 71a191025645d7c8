// validate: the Monte Carlo of `pneumo validate` with its options, returning the validation block
// that the CLI writes into the gains file. The CLI's choice of box and trajectory lives in its
// command file's anonymous namespace, so it is restated here (ChooseBox, ChooseTrajectory) with the
// same order and the same words.
#include <algorithm>
#include <cstdio>
#include <string>
#include <thread>

#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "input_checks.hpp"
#include "json_convert.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/certificate_block.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/validation_block.hpp"
#include "pneumo/validate/junit.hpp"
#include "pneumo/validate/report.hpp"
#include "pneumo/validate/validation.hpp"
#include "pneumo/validate/validation_json.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {

struct Blocks {
  std::optional<model::CertificateBlock> certificate;
  std::optional<model::ValidationBlock> validation;
};

// box=, else the box the validation block covered, else the certificate's box x box_fraction,
// else Table I.
model::UncertaintyBox ChooseBox(const py::object& box_arg, const std::string& gains_name, const Blocks& blocks,
                                std::string* source) {
  if (!box_arg.is_none()) {
    *source = IsPath(box_arg) ? "--box " + PathOf(box_arg) : std::string("box= (a dict)");
    if (blocks.certificate) *source += " (instead of the certificate's box)";
    return BoxArg(box_arg, "box");
  }
  if (blocks.validation) {
    *source = "the validation block's box (" + blocks.validation->box_source + ")";
    return blocks.validation->box;
  }
  if (const auto& c = blocks.certificate) {
    if (!(c->box_fraction > 0.0))
      throw model::FormatError(gains_name + ": /certificate/box_fraction: 0 (the nominal model alone): "
                               "give the box to validate over with box=");
    char text[96];
    std::snprintf(text, sizeof text, "the certificate's box x box_fraction %.4g", c->box_fraction);
    *source = text;
    return validate::ScaledBox(c->box, c->box_fraction);
  }
  *source = "Table I (no certificate box, no --box)";
  return model::UncertaintyBox{};
}

// trajectory=, else the validation block's, else the certificate's, else the paper's.
model::Trajectory ChooseTrajectory(const py::object& trajectory_arg, const model::Gains& gains,
                                   const Blocks& blocks, const std::string& gains_name, std::string* name) {
  if (!trajectory_arg.is_none()) {
    *name = NameOf(trajectory_arg, "trajectory");
    return TrajectoryArg(trajectory_arg, "trajectory");
  }
  if (blocks.validation && blocks.validation->trajectory) {
    *name = gains_name + ": the validation block's trajectory";
    return *blocks.validation->trajectory;
  }
  if (blocks.certificate && blocks.certificate->trajectory) {
    *name = gains_name + ": the certificate's trajectory";
    return *blocks.certificate->trajectory;
  }
  *name = "the paper's trajectory";
  return model::PaperTrajectory(gains.model.geometry.stroke_m);
}

py::dict Validate(const py::object& gains_arg, const std::string& plant, const py::object& box_arg,
                  const py::object& spec_arg, std::size_t runs, std::uint64_t seed, int threads,
                  const std::string& sampling, std::size_t falsify, const py::object& trajectory_arg,
                  const py::object& rig_arg, bool no_write, const py::object& report, const py::object& junit) {
  if (plant != "model" && plant != "rig") throw py::value_error("plant must be 'model' or 'rig'");
  if (sampling != "lhs" && sampling != "uniform") throw py::value_error("sampling must be 'lhs' or 'uniform'");
  CheckRange("runs", static_cast<double>(runs), 0, 1e7);
  CheckRange("threads", threads, 0, 256);
  CheckRange("falsify", static_cast<double>(falsify), 0, 1e8);
  const std::string gains_name = NameOf(gains_arg, "gains");
  const model::Gains gains = GainsArg(gains_arg, "gains");
  const validate::Spec spec = spec_arg.is_none() ? validate::DefaultSpec() : SpecArg(spec_arg, "spec");
  const Blocks blocks{model::CertificateOf(gains, gains_name), model::ValidationOf(gains, gains_name)};

  validate::Scenario s;
  s.gains = gains;
  std::string trajectory_name;
  s.trajectory = ChooseTrajectory(trajectory_arg, gains, blocks, gains_name, &trajectory_name);
  std::string box_source;
  s.box = ChooseBox(box_arg, gains_name, blocks, &box_source);
  s.plant = plant == "rig" ? validate::PlantKind::kRig : validate::PlantKind::kModel;
  s.rig = rig_arg.is_none() ? rig::DefaultRigParams() : RigArg(rig_arg, "rig");
  apps::CheckTrajectoryFits(s.trajectory, trajectory_name, gains.model, gains_name + "'s model",
                            s.plant == validate::PlantKind::kRig ? &s.rig : nullptr);
  // Every output before the runs, as the CLI. A dict has no file to write the block into.
  const bool write_back = !no_write && IsPath(gains_arg);
  const std::string report_dir = report.is_none() ? "" : PathOf(report);
  const std::string junit_path = junit.is_none() ? "" : PathOf(junit);
  if (write_back) model::CheckWritable(gains_name);
  if (!junit_path.empty()) model::CheckWritable(junit_path);
  if (!report_dir.empty()) model::CheckDirectoryWritable(report_dir);

  validate::ValidationOptions options;
  options.sampling = {runs, seed, validate::ParseSamplingMethod(sampling), true};
  options.threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  options.falsify_budget = falsify;
  options.keep_traces_below = report_dir.empty() ? 0 : 2000;
  nlohmann::json block;
  std::string report_path;
  {
    py::gil_scoped_release release;
    const validate::ValidationResult r = validate::Validate(s, spec, options);
    block = validate::ValidationBlock(r, spec, box_source);
    if (!report_dir.empty()) {
      char hint[160];
      std::snprintf(hint, sizeof hint, "--plant %s --runs %zu --seed %llu --sampling %s", plant.c_str(), runs,
                    static_cast<unsigned long long>(seed), sampling.c_str());
      const validate::ReportOptions ro{gains_name, box_source, "pneumo.validate (Python)", hint, "gnuplot"};
      report_path = validate::WriteReport(report_dir, r, spec, ro).markdown_path;
    }
    if (!junit_path.empty()) validate::WriteJUnit(junit_path, r, spec, gains_name);
    if (write_back) validate::WriteValidationIntoGains(gains_name, block);
  }
  py::dict out = ToPython(block);
  if (!report_path.empty()) out["report"] = report_path;
  return out;
}

}  // namespace

void RegisterValidate(py::module_& m) {
  m.def("validate", &Validate, py::arg("gains"), py::kw_only(), py::arg("plant") = "model",
        py::arg("box") = py::none(), py::arg("spec") = py::none(), py::arg("runs") = 1000, py::arg("seed") = 1,
        py::arg("threads") = 0, py::arg("sampling") = "lhs", py::arg("falsify") = 0,
        py::arg("trajectory") = py::none(), py::arg("rig") = py::none(), py::arg("no_write") = false,
        py::arg("report") = py::none(), py::arg("junit") = py::none(),
        R"(Monte Carlo of a gains file over the uncertainty box with a verdict from a spec, as
`pneumo validate` (its flags as keywords, its defaults; threads 0: all cores; box default the
validation block's, else the certificate's x box_fraction, else Table I). As the CLI, the block is
written back into a gains *file* unless no_write=True (a dict is left as it is).

Returns the validation block (validate/validation_json.hpp): tool, plant, trajectory, box,
box_source, sampling, runs, seed, spec, aggregates, worst_runs, verdict {pass, failures,
failure_probability_upper, rules, ...}, worst_case, binds; "report": report.md when asked.)");
}

}  // namespace pneumo::python
