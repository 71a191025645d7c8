// Fixed-step RK4 for a carriage with dry friction that really sticks, and optional end stops.
//
// Coulomb friction is discontinuous at v = 0, so a plain integrator either chatters there or
// needs a tiny step. Here the motion is hybrid: while sliding, RK4 with the friction of sgn(v);
// a step in which v changes sign is cut at the (linearly interpolated) crossing, where the carriage
// sticks if |drive force| <= breakaway force; while stuck, v = 0 and only the other states move,
// until the drive force exceeds the breakaway force. An end stop is an inelastic contact: the step
// is cut where y reaches it, v becomes 0, and the carriage stays there while pushed into it.
// (The crossing is located by regula falsi, so events cost a few extra RK4 steps.)
// The direction of sliding is part of the mode and fixed over a step, so the friction force seen
// by the four RK4 stages is smooth; a sign change of v inside the step is then a clean event.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace pneumo::model {

enum class Motion { kStuck, kForward, kBackward };  // sliding towards +y / -y

// +1, -1 or 0: the sign that sliding friction opposes.
inline double Direction(Motion m) {
  return m == Motion::kForward ? 1.0 : (m == Motion::kBackward ? -1.0 : 0.0);
}

// A System provides:
//   using State = ...;                 // with double members v_m_s and y_m, + and scalar *
//   State Rate(const State&, Motion) const;   // friction opposes Direction(motion); kStuck
//                                             // must give zero dv/dt and dy/dt
//   double DriveForce(const State&) const;    // all forces on the carriage except friction
//   double BreakawayForce(const State&) const;
//   double lower_stop_m() const, upper_stop_m() const;   // +-infinity when there are none
template <class System>
typename System::State Rk4Step(const System& sys, const typename System::State& x, double h,
                               Motion motion) {
  const auto k1 = sys.Rate(x, motion);
  const auto k2 = sys.Rate(x + (0.5 * h) * k1, motion);
  const auto k3 = sys.Rate(x + (0.5 * h) * k2, motion);
  const auto k4 = sys.Rate(x + h * k3, motion);
  return x + (h / 6.0) * (k1 + (2.0 * k2) + (2.0 * k3) + k4);
}

// Advances `*x` by `duration_s` in steps no longer than `max_step_s`. `*motion` carries the
// stick/slip mode across calls.
template <class System>
void IntegrateStickSlip(const System& sys, double duration_s, double max_step_s,
                        typename System::State* x, Motion* motion) {
  constexpr double kMinStep = 1e-9;  // below this an event is taken at the current point
  const int steps = std::max(1, static_cast<int>(std::ceil(duration_s / max_step_s - 1e-9)));
  const double h_nominal = duration_s / steps;
  const double lo = sys.lower_stop_m();
  const double hi = sys.upper_stop_m();
  for (int i = 0; i < steps; ++i) {
    double remaining = h_nominal;
    for (int guard = 0; remaining > kMinStep && guard < 8; ++guard) {
      if (*motion == Motion::kStuck) {
        const double drive = sys.DriveForce(*x);
        const bool into_stop = (x->y_m >= hi && drive > 0.0) || (x->y_m <= lo && drive < 0.0);
        if (!into_stop && std::abs(drive) > sys.BreakawayForce(*x))
          *motion = drive > 0.0 ? Motion::kForward : Motion::kBackward;
      }
      double h = remaining;
      auto next = Rk4Step(sys, *x, h, *motion);
      if (*motion == Motion::kStuck) {
        // Breakaway inside the step: stop the stuck step where |drive| reaches the breakaway
        // force (regula falsi), so that sliding starts on time rather than at the next step.
        auto excess = [&](const typename System::State& s) {
          return std::abs(sys.DriveForce(s)) - sys.BreakawayForce(s);
        };
        const double e1 = excess(next);
        const bool pinned = (x->y_m >= hi && sys.DriveForce(next) > 0.0) ||
                            (x->y_m <= lo && sys.DriveForce(next) < 0.0);
        if (e1 > 0.0 && !pinned) {
          double a = 0.0, ea = excess(*x), b = 1.0, eb = e1;
          double theta = ea < 0.0 ? a + (b - a) * ea / (ea - eb) : 0.0;
          for (int it = 0; it < 2 && ea < 0.0 && h * theta > kMinStep; ++it) {
            const double e = excess(Rk4Step(sys, *x, h * theta, *motion));
            if (e < 0.0) a = theta, ea = e;
            else b = theta, eb = e;
            theta = a + (b - a) * ea / (ea - eb);
          }
          h *= std::clamp(theta, 0.0, 1.0);
          next = h > kMinStep ? Rk4Step(sys, *x, h, *motion) : *x;
          const double drive = sys.DriveForce(next);
          *motion = drive > 0.0 ? Motion::kForward : Motion::kBackward;
        }
      } else {
        const double direction = Direction(*motion);
        const bool reversed = next.v_m_s * direction < 0.0;
        const bool past_stop = next.y_m > hi || next.y_m < lo;
        // Take whichever event comes first in the step.
        double theta_stop = 2.0, theta_reverse = 2.0, stop = 0.0;
        if (past_stop) {
          stop = next.y_m > hi ? hi : lo;
          theta_stop = std::clamp((stop - x->y_m) / (next.y_m - x->y_m), 0.0, 1.0);
        }
        bool stays_stuck = false;
        if (reversed) {
          // Regula falsi on v over the step: two refinements put the crossing within O(h^3).
          double a = 0.0, va = x->v_m_s, b = 1.0, vb = next.v_m_s;
          // Sliding from rest (just broken away): v = 0 at the start is not the crossing sought,
          // which is v's return to 0 after it took the sliding sign; bracket that from inside
          // the step (else the step would be cut to zero length again and again).
          for (double t = 0.5; va * direction <= 0.0 && t * h > kMinStep; t *= 0.5) {
            const double v = Rk4Step(sys, *x, h * t, *motion).v_m_s;
            if (v * direction > 0.0) a = t, va = v;
            else b = t, vb = v;
          }
          stays_stuck = va * direction <= 0.0;  // it cannot move at all: a stuck step
          theta_reverse = stays_stuck ? 1.0 : a + (b - a) * va / (va - vb);
          for (int it = 0; !stays_stuck && it < 2 && h * theta_reverse > kMinStep; ++it) {
            const double v = Rk4Step(sys, *x, h * theta_reverse, *motion).v_m_s;
            if (v * direction > 0.0) a = theta_reverse, va = v;
            else b = theta_reverse, vb = v;
            theta_reverse = a + (b - a) * va / (va - vb);
          }
          theta_reverse = std::clamp(theta_reverse, 0.0, 1.0);
        }
        if (stays_stuck) {
          next = Rk4Step(sys, *x, h, Motion::kStuck);
          *motion = Motion::kStuck;
        } else if (past_stop || reversed) {
          const bool stop_first = theta_stop <= theta_reverse;
          h *= stop_first ? theta_stop : theta_reverse;
          next = h > kMinStep ? Rk4Step(sys, *x, h, *motion) : *x;
          next.v_m_s = 0.0;
          if (stop_first) {
            next.y_m = stop;
            *motion = Motion::kStuck;
          } else {
            const double drive = sys.DriveForce(next);
            *motion = std::abs(drive) <= sys.BreakawayForce(next)
                          ? Motion::kStuck
                          : (drive > 0.0 ? Motion::kForward : Motion::kBackward);
          }
        }
      }
      *x = next;
      remaining -= h;
    }
    if (remaining > kMinStep) {
      // Eight events in one step: the carriage chatters between sticking and sliding at the
      // breakaway force (Zeno). Its Filippov motion there is to stay at v = 0; the pressures must
      // still move for the rest of the step, or time is lost and the plant freezes.
      x->v_m_s = 0.0;
      *motion = Motion::kStuck;
      *x = Rk4Step(sys, *x, remaining, Motion::kStuck);
    }
  }
}

inline constexpr double kNoStop = std::numeric_limits<double>::infinity();

}  // namespace pneumo::model
