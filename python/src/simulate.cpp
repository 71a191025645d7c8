// simulate: one closed-loop run of a gains file, as `pneumo simulate` runs it (the same
// ClosedLoopSimulator that validate's Monte Carlo runs), with the time series as NumPy arrays.
#include <memory>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "arguments.hpp"
#include "bindings.hpp"
#include "input_checks.hpp"
#include "csv_dicts.hpp"
#include "json_convert.hpp"
#include "metrics_output.hpp"
#include "pneumo/model/atomic_file.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/model/validation_block.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/validate/closed_loop.hpp"

namespace py = pybind11;

namespace pneumo::python {
namespace {


py::dict Simulate(const py::object& gains_arg, const std::string& plant_kind, std::optional<double> mass_kg,
                  bool ideal_sensors, std::uint64_t seed, const py::object& log_path,
                  const py::object& trajectory_arg, const py::object& rig_arg) {
  if (plant_kind != "model" && plant_kind != "rig")
    throw py::value_error("plant must be 'model' or 'rig', found '" + plant_kind + "'");
  if (mass_kg) CheckRange("mass_kg", *mass_kg, 1e-300, 1e4);
  const std::string gains_name = NameOf(gains_arg, "gains");
  const model::Gains gains = GainsArg(gains_arg, "gains");
  // trajectory=, else the one the gains were validated on, else the paper's.
  const std::optional<model::ValidationBlock> validation = model::ValidationOf(gains, gains_name);
  const std::optional<model::Trajectory> validated =
      validation ? validation->trajectory : std::optional<model::Trajectory>();
  const bool given = !trajectory_arg.is_none();
  const model::Trajectory trajectory = given       ? TrajectoryArg(trajectory_arg, "trajectory")
                                       : validated ? *validated
                                                   : model::PaperTrajectory(gains.model.geometry.stroke_m);
  if (validated && given && !model::SameSegments(trajectory, *validated))
    PyErr_WarnEx(PyExc_UserWarning,
                 ("the trajectory is not the one " + gains_name +
                  " was validated on: what its validation shows does not cover this run").c_str(), 1);
  const std::string trajectory_name = given       ? NameOf(trajectory_arg, "trajectory")
                                      : validated ? gains_name + ": /validation/trajectory"
                                                  : std::string("the paper's trajectory");
  std::optional<rig::RigParams> rig_params;
  if (plant_kind != "model")
    rig_params = rig_arg.is_none() ? rig::DefaultRigParams() : RigArg(rig_arg, "rig");
  apps::CheckTrajectoryFits(trajectory, trajectory_name, gains.model, gains_name + "'s model",
                            rig_params ? &*rig_params : nullptr);
  const std::string log = log_path.is_none() ? std::string() : PathOf(log_path);
  if (!log.empty()) model::CheckWritable(log);

  const double Ts = gains.controller.sample_time_s;
  std::unique_ptr<model::Plant> plant;
  model::Model plant_model = gains.model;
  if (plant_kind == "model") {
    if (mass_kg) plant_model.mechanics.mass_kg = *mass_kg;
    model::ModelPlantOptions options = model::PlantOptionsOf(gains.model, Ts);
    options.sensors.ideal = ideal_sensors;
    options.seed = seed;
    plant = std::make_unique<model::ModelPlant>(plant_model, options);
  } else {
    rig::RigParams params = *rig_params;
    if (mass_kg) params.mass_kg = *mass_kg;
    params.sample_time_s = Ts;
    plant_model.mechanics.mass_kg = params.mass_kg;
    rig::VirtualRigOptions options;
    options.seed = seed;
    options.ideal_sensors = ideal_sensors;
    plant = std::make_unique<rig::VirtualRig>(params, options);
  }

  model::TwistingLaw law(gains);
  validate::ClosedLoopSimulator simulator(trajectory);
  validate::Trace trace;
  validate::RunResult result;
  {
    py::gil_scoped_release release;
    result = simulator.Run(plant.get(), &law, &trace);
    if (!log.empty()) model::WriteLog(log, validate::ToLog(trace, Ts, plant_model));
  }

  // `pneumo simulate --json`, then the time series (as the controller measured them, and the
  // true position).
  nlohmann::json j = apps::MetricsToJson(result.metrics);
  j["plant"] = plant_kind;
  j["mass_kg"] = plant_model.mechanics.mass_kg;
  j["seed"] = seed;
  j["ideal_sensors"] = ideal_sensors;
  j["touched_end_stop"] = result.stopped_at_end_stop;
  py::dict out = ToPython(j);
  out["t_s"] = Array(trace.t_s);
  out["y_m"] = Array(trace.y_m);
  out["true_y_m"] = Array(trace.true_y_m);
  out["y_ref_m"] = Array(trace.y_ref_m);
  out["v_m_s"] = Array(trace.v_m_s);
  out["u_V"] = Array(trace.u_V);
  out["p_P_Pa"] = Array(trace.p_P_Pa);
  out["p_N_Pa"] = Array(trace.p_N_Pa);
  out["s"] = Array(trace.s);
  return out;
}

}  // namespace

void RegisterSimulate(py::module_& m) {
  m.def("simulate", &Simulate, py::arg("gains"), py::kw_only(), py::arg("plant") = "model",
        py::arg("mass_kg") = py::none(), py::arg("ideal_sensors") = false, py::arg("seed") = 1,
        py::arg("log") = py::none(), py::arg("trajectory") = py::none(), py::arg("rig") = py::none(),
        R"(Runs the law of a gains file (path or dict) in closed loop, as `pneumo simulate` does.

plant: "model" (the gains' nominal model) or "rig" (the virtual rig, `rig`: a pneumo.rig/1 path
or dict, default its defaults); mass_kg: the plant's moving mass (default the model's / rig's);
ideal_sensors: exact state; seed: of the sensor noise; log: also write the run as pneumo.log/1;
trajectory: pneumo.trajectory/1 (default the one the gains were validated on, else the paper's).

Returns `pneumo simulate --json`'s dict (metrics in SI, plant, mass_kg, seed, ideal_sensors,
touched_end_stop) with the run's time series as NumPy arrays: t_s, y_m (measured), true_y_m,
y_ref_m, v_m_s, u_V, p_P_Pa, p_N_Pa, s (the sliding variable).)");
}

}  // namespace pneumo::python
