#include "pneumo/runtime/session.hpp"

#include "pneumo/runtime/supervisor.hpp"

namespace pneumo::runtime {

RunReport RunSession(Bench* bench, const model::Gains& gains, const std::string& name,
                     const model::Trajectory& trajectory, const SessionOptions& options,
                     const std::atomic<bool>* interrupt) {
  const BenchSample first = bench->Start();
  ControllerOptions controller = options.controller;
  std::unique_ptr<Controller> c;
  GateResult gate;
  try {
    gate = CheckGains(gains, name, bench->sample_time_s(), options.gate);
    controller.limits = options.use_custom_limits ? options.limits : DefaultSafetyLimits(gains.model);
    controller.unverified = !gate.verified;
    controller.gains_name = name;
    c = std::make_unique<Controller>(bench, gains, trajectory, controller);
    c->Prepare(first);
  } catch (...) {
    // Refused before the loop: valves to null and the bench stopped, then the reason.
    SendStop(bench, first.seq);  // not answered yet: a fresh seq
    throw;
  }
  (void)c->RunLoop(interrupt);
  RunReport report = c->Finish();
  report.waived = gate.waived;
  return report;
}

}  // namespace pneumo::runtime
