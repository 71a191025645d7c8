// The controller of eq. 12-18, sampled, exactly as formats.md's Gains section states it.
// This is the only implementation of the law: simulation, validation and the runtime use it.
//
//   s   = v - dy_ref + lambda (y - y_ref)                                   (eq. 12)
//   v_c = -alpha_m sgn(s) if s ds <= 0, else -alpha_M sgn(s)                (twisting, eq. 18)
//   u   = (v_c - A0) / B0, clipped to +-u_max                               (eq. 15)
//
// A0, B0: eq. 14 on the nominal model with F = -F_ext / M and dF/dt = 0 (dry friction is left in
// the perturbation, as in the paper). ds is the change of s since the previous sample.
#pragma once

#include "pneumo/model/actuator.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/model/measurement.hpp"
#include "pneumo/model/trajectory.hpp"

namespace pneumo::model {

struct DriftAndGain {
  double A0{};  // m/s^3
  double B0{};  // m/s^3 per V
};

// Eq. 14 at state x for an input of sign `input_sign`: s'' = A0 + B0 u when the nominal model is
// the truth and F = -F_ext / M.
DriftAndGain NominalDriftAndGain(const ActuatorParams<double>& nominal, const State& x,
                                 const ReferencePoint& ref, double lambda_per_s, int input_sign);

// The sliding variable of eq. 12.
inline double SlidingVariable(const Measurement& m, const ReferencePoint& ref,
                              double lambda_per_s) {
  return m.v_m_s - ref.dy_m_s + lambda_per_s * (m.y_m - ref.y_m);
}

struct LawOutput {
  double u_V{};
  double s{};
  double ds{};
  double v_c{};
  double A0{};
  double B0{};
  bool saturated{};
};

// Stateful (it keeps the previous s), allocation-free per step. Holds a copy of the gains.
class TwistingLaw {
 public:
  // Throws std::invalid_argument when the settings are not a usable twisting law.
  explicit TwistingLaw(const Gains& gains);
  TwistingLaw(const TwistingLaw&) = delete;
  TwistingLaw& operator=(const TwistingLaw&) = delete;

  // Forgets the previous sample (the next step has ds = 0, hence uses alpha_m).
  void Reset();
  LawOutput Step(const Measurement& m, const ReferencePoint& ref);

  const ControllerSettings& settings() const { return gains_.controller; }
  const Model& nominal() const { return gains_.model; }

 private:
  Gains gains_;
  ActuatorParams<double> params_;
  double previous_s_{};
  bool has_previous_{false};
};

}  // namespace pneumo::model
