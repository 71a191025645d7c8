#include "pneumo/runtime/session.hpp"

#include "pneumo/runtime/supervisor.hpp"

namespace pneumo::runtime {

RunReport RunSession(Bench* bench, const model::Gains& gains, const std::string& name,
                     const model::Trajectory& trajectory, const SessionOptions& options,
                     const std::atomic<bool>* interrupt) {
  // Everything that can refuse or take time comes before the first hello: the bench's first
  // sample must find the controller ready (formats.md's session start).
  const GateResult gate = CheckGains(gains, name, options.gate);
  ControllerOptions controller = options.controller;
  controller.limits = options.use_custom_limits ? options.limits : DefaultSafetyLimits(gains.model);
  controller.unverified = !gate.accepted;
  controller.gains_name = name;
  Controller c(bench, gains, trajectory, controller);
  c.Prepare();

  const BenchSample first = bench->Start(interrupt);
  try {
    CheckSampleTime(gains, name, bench->sample_time_s());
    c.Begin(first);
  } catch (...) {
    // Refused once the bench runs: valves to null and the bench stopped, then the reason.
    SendStop(bench, first.seq);  // not answered yet: a fresh seq
    throw;
  }
  (void)c.RunLoop(interrupt);
  RunReport report = c.Finish();
  report.waived = gate.waived;
  report.proof = gate.proof;
  return report;
}

}  // namespace pneumo::runtime
