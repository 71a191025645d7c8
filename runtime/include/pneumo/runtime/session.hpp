// One run as pneumo-run does it, as a library call: start the bench, gate the gains against it,
// run the loop, and return the report (its log ready to write). A refused gains file stops the
// bench (u = 0, stop flag) before the exception leaves.
#pragma once

#include <atomic>
#include <string>

#include "pneumo/model/gains.hpp"
#include "pneumo/model/trajectory.hpp"
#include "pneumo/runtime/bench.hpp"
#include "pneumo/runtime/controller.hpp"
#include "pneumo/runtime/gains_gate.hpp"

namespace pneumo::runtime {

struct SessionOptions {
  GateOptions gate;
  // Limits: DefaultSafetyLimits(gains.model) unless set here.
  bool use_custom_limits{false};
  SafetyLimits limits;
  ControllerOptions controller;  // its limits/unverified/gains_name are filled in by RunSession
};

// Throws what Bench::Start and CheckGains throw. `name` is the gains file's name for messages.
RunReport RunSession(Bench* bench, const model::Gains& gains, const std::string& name,
                     const model::Trajectory& trajectory, const SessionOptions& options,
                     const std::atomic<bool>* interrupt);

}  // namespace pneumo::runtime
