// One run as pneumo-run does it, as a library call: gate the gains, prepare the controller and
// start its logger, and only then start the bench (its first hello); check the bench's period,
// run the loop, and return the report (its log ready to write). Gains refused before the start
// never reach the bench; refused after it, the bench is stopped before the exception leaves.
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
