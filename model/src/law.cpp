#include "pneumo/model/law.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pneumo::model {

DriftAndGain NominalDriftAndGain(const ActuatorParams<double>& a, const State& x,
                                 const ReferencePoint& ref, double lambda, int input_sign) {
  const auto c = CoefficientsOf(a, x, input_sign);
  const double* k = c.k;
  const double V_P = VolumeP(a, x.y_m), V_N = VolumeN(a, x.y_m);
  const double F = -a.external_force_N / a.mass_kg;  // known part of the perturbation; dF/dt = 0
  const double acceleration = k[7] * x.p_P_Pa + k[8] * x.p_N_Pa + k[9] * x.v_m_s + F;
  DriftAndGain r;
  r.A0 = k[7] / V_P * (k[1] + k[3] * x.p_P_Pa * x.v_m_s) +
         k[8] / V_N * (k[4] + k[6] * x.p_N_Pa * x.v_m_s) + k[9] * acceleration - ref.dddy_m_s3 +
         lambda * (acceleration - ref.ddy_m_s2);
  r.B0 = k[7] * k[2] / V_P + k[8] * k[5] / V_N;
  return r;
}

TwistingLaw::TwistingLaw(const Gains& gains) : gains_(gains), params_(ParamsOf(gains_.model)) {
  const ControllerSettings& c = gains_.controller;
  if (c.law != "twisting") throw std::invalid_argument("law: only 'twisting' is implemented");
  if (!(c.alpha_m > 0.0 && c.alpha_M > c.alpha_m))
    throw std::invalid_argument("law: the twisting law needs 0 < alpha_m < alpha_M");
  if (!(c.lambda_per_s > 0.0 && c.sample_time_s > 0.0 && c.u_max_V > 0.0))
    throw std::invalid_argument("law: lambda, sample time and u_max must be positive");
}

void TwistingLaw::Reset() {
  previous_s_ = 0.0;
  has_previous_ = false;
}

LawOutput TwistingLaw::Step(const Measurement& m, const ReferencePoint& ref) {
  const ControllerSettings& c = gains_.controller;
  LawOutput out;
  out.s = SlidingVariable(m, ref, c.lambda_per_s);
  out.ds = has_previous_ ? out.s - previous_s_ : 0.0;
  previous_s_ = out.s;
  has_previous_ = true;

  const double sign_s = out.s > 0.0 ? 1.0 : (out.s < 0.0 ? -1.0 : 0.0);
  out.v_c = -(out.s * out.ds <= 0.0 ? c.alpha_m : c.alpha_M) * sign_s;

  const State x{m.p_P_Pa, m.p_N_Pa, m.v_m_s, m.y_m};
  // B0 > 0, so sgn u = sgn(v_c - A0); A0 does not depend on the sign of u, B0 does.
  const DriftAndGain filling = NominalDriftAndGain(params_, x, ref, c.lambda_per_s, +1);
  const int sign_u = out.v_c - filling.A0 >= 0.0 ? +1 : -1;
  out.A0 = filling.A0;
  out.B0 = sign_u > 0 ? filling.B0
                      : NominalDriftAndGain(params_, x, ref, c.lambda_per_s, -1).B0;
  // Outside the model's domain the polynomials may give B0 <= 0: no inversion, valves to null.
  const double u = out.B0 > 0.0 ? (out.v_c - out.A0) / out.B0 : 0.0;
  out.u_V = std::clamp(u, -c.u_max_V, c.u_max_V);
  out.saturated = std::abs(u) > c.u_max_V;
  if (!std::isfinite(out.u_V)) out.u_V = 0.0;  // non-finite sensors: valves to null
  return out;
}

}  // namespace pneumo::model
