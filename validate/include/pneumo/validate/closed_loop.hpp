// One closed-loop run: the law at its sample time, zero-order hold on a plant (the perturbed
// nominal model or the virtual rig), metrics on the true position.
#pragma once

#include <vector>

#include "pneumo/model/law.hpp"
#include "pneumo/model/log_io.hpp"
#include "pneumo/model/plant.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/validate/metrics.hpp"

namespace pneumo::validate {

// The time series of a run, as measured by the controller (what a bench log holds).
struct Trace {
  std::vector<double> t_s, u_V, p_P_Pa, p_N_Pa, y_m, v_m_s, y_ref_m, true_y_m, s;
  void Reserve(std::size_t n);
  void Clear();
};

struct RunResult {
  Metrics metrics;
  bool stopped_at_end_stop{};  // the carriage touched an end stop during the run
};

// Reusable across runs: holds the metrics workspace for one trajectory.
class ClosedLoopSimulator {
 public:
  explicit ClosedLoopSimulator(const model::Trajectory& trajectory);
  ClosedLoopSimulator(const model::Trajectory& trajectory, const MetricsOptions& options);

  // Resets plant and law, runs the whole trajectory (plus nothing after it). When `trace` is not
  // null it receives every sample.
  RunResult Run(model::Plant* plant, model::TwistingLaw* law, Trace* trace = nullptr);

  std::size_t samples(double sample_time_s) const;

 private:
  const model::Trajectory* trajectory_;
  MetricsAccumulator metrics_;
};

// A trace as a `pneumo.log/1` log with a y_ref column; `metadata` is added to the header.
model::RigLog ToLog(const Trace& trace, double sample_time_s, const model::Model& plant_model);

}  // namespace pneumo::validate
