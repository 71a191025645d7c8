#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "pneumo/model/errors.hpp"
#include "pneumo/rig/experiments.hpp"
#include "pneumo/rig/random.hpp"

namespace pneumo::rig {

model::Trajectory RandomReference(const RandomReferenceOptions& o, std::uint64_t seed) {
  PNEUMO_THROW_UNLESS(o.duration_s > 0.0 && o.amplitude_m >= 0.0 && o.move_min_s > 0.0 &&
                          o.move_max_s >= o.move_min_s && o.hold_min_s > 0.0 &&
                          o.hold_max_s >= o.hold_min_s && o.peak_velocity_m_s > 0.0 &&
                          o.initial_hold_s > 0.0,
                      "RandomReference: inconsistent options");
  std::mt19937_64 rng(DeriveSeed(seed, kReferenceStream));
  std::vector<model::Segment> segments;
  segments.push_back({model::Segment::Kind::kHold, o.initial_hold_s, 0.0});
  double t = o.initial_hold_s;
  double y = 0.0;
  while (t < o.duration_s) {
    const double target = Uniform(&rng, -o.amplitude_m, o.amplitude_m);
    // Peak speed of a quintic move is 15 D / (8 T).
    const double slowest = 15.0 * std::abs(target - y) / (8.0 * o.peak_velocity_m_s);
    const double move = std::max(Uniform(&rng, o.move_min_s, o.move_max_s), slowest);
    const double hold = Uniform(&rng, o.hold_min_s, o.hold_max_s);
    segments.push_back({model::Segment::Kind::kMove, move, target});
    segments.push_back({model::Segment::Kind::kHold, hold, target});
    t += move + hold;
    y = target;
  }
  return model::Trajectory(0.0, std::move(segments));
}

}  // namespace pneumo::rig
