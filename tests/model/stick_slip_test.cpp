// The hybrid stick-slip integrator on a toy system whose drive force oscillates around the
// breakaway force faster than the step: every step is full of stick/slip events.
#include "pneumo/model/stick_slip.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace pneumo::model {
namespace {

struct ToyState {
  double clock_s{}, v_m_s{}, y_m{};
  friend ToyState operator+(const ToyState& a, const ToyState& b) {
    return {a.clock_s + b.clock_s, a.v_m_s + b.v_m_s, a.y_m + b.y_m};
  }
  friend ToyState operator*(double k, const ToyState& a) {
    return {k * a.clock_s, k * a.v_m_s, k * a.y_m};
  }
};

// Mass 1 kg, Coulomb = breakaway = 20 N; the drive is 20 N + 1 N sin(2 pi 10 kHz t): it crosses
// the breakaway force twenty times per 1 ms step.
struct ChatteringAtBreakaway {
  using State = ToyState;
  static constexpr double kFriction = 20.0;
  double DriveForce(const State& x) const {
    return kFriction + std::sin(2.0 * M_PI * 1.0e4 * x.clock_s);
  }
  double BreakawayForce(const State&) const { return kFriction; }
  State Rate(const State& x, Motion m) const {
    if (m == Motion::kStuck) return {1.0, 0.0, 0.0};
    return {1.0, DriveForce(x) - kFriction * Direction(m), x.v_m_s};
  }
  double lower_stop_m() const { return -kNoStop; }
  double upper_stop_m() const { return kNoStop; }
};

TEST(StickSlip, NoTimeIsLostWhenTheCarriageChattersAtTheBreakawayForce) {
  const ChatteringAtBreakaway sys;
  ToyState x;
  Motion motion = Motion::kStuck;
  for (int k = 0; k < 100; ++k) IntegrateStickSlip(sys, 4.0e-3, 1.0e-3, &x, &motion);
  // Every state but the carriage's keeps moving: the clock has advanced by exactly 0.4 s.
  EXPECT_NEAR(x.clock_s, 0.4, 1e-12);
  // The drive exceeds friction by at most 1 N: the carriage barely moves (|a| <= 1 m/s^2 over
  // 0.05 ms half-periods).
  EXPECT_LT(std::abs(x.v_m_s), 1e-4);
}

}  // namespace
}  // namespace pneumo::model
