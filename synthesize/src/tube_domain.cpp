// A tube around the reference trajectory: per time slice, the reference's ranges and the
// pressures of nominal closed-loop simulations, with margins.
#include <algorithm>
#include <cmath>
#include <vector>

#include "pneumo/model/box.hpp"
#include "pneumo/model/law.hpp"
#include "pneumo/model/model_plant.hpp"
#include "pneumo/synthesize/domain.hpp"
#include "reference_ranges.hpp"

namespace pneumo::synthesize {
namespace {

struct Sample {
  double t, p_P, p_N, y, v;
};

// One closed-loop run of the law on the model with the given mass factor, ideal sensors.
std::vector<Sample> Simulate(const model::Model& nominal, double mass_factor,
                             const model::Trajectory& trajectory, const TubeOptions& o) {
  model::Gains gains;
  gains.controller.alpha_m = o.sim_alpha_m;
  gains.controller.alpha_M = o.sim_alpha_M;
  gains.controller.lambda_per_s = o.sim_lambda_per_s;
  gains.controller.sample_time_s = o.sample_time_s;
  gains.controller.u_max_V = o.u_max_V;
  gains.model = nominal;
  model::TwistingLaw law(gains);
  model::Perturbation p;
  p.mass = mass_factor;
  model::ModelPlantOptions plant_options;
  plant_options.sample_time_s = o.sample_time_s;
  plant_options.sensors.ideal = true;
  plant_options.sensors.position_span_m = nominal.geometry.stroke_m;
  model::ModelPlant plant(model::Perturbed(nominal, p), plant_options);
  plant.Reset(trajectory.initial_position_m());
  std::vector<Sample> samples;
  const auto n = static_cast<std::size_t>(std::floor(trajectory.duration_s() / o.sample_time_s)) + 1;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * o.sample_time_s;
    const model::Measurement m = plant.Measure();
    const model::State x = plant.true_state();
    samples.push_back({t, x.p_P_Pa, x.p_N_Pa, x.y_m, x.v_m_s});
    plant.Advance(law.Step(m, trajectory.At(t)).u_V, o.sample_time_s);
  }
  return samples;
}

bool Contains(const Range& outer, const Range& inner) {
  return outer.lo <= inner.lo && inner.hi <= outer.hi;
}

bool Contains(const DomainBox& a, const DomainBox& b) {
  return Contains(a.p_P_Pa, b.p_P_Pa) && Contains(a.p_N_Pa, b.p_N_Pa) && Contains(a.y_m, b.y_m) &&
         Contains(a.v_m_s, b.v_m_s) && Contains(a.ddy_ref_m_s2, b.ddy_ref_m_s2) &&
         Contains(a.dddy_ref_m_s3, b.dddy_ref_m_s3);
}

void Include(Range* r, double x) {
  r->lo = std::min(r->lo, x);
  r->hi = std::max(r->hi, x);
}

}  // namespace

Domain TubeDomain(const model::Model& nominal, const model::UncertaintyBox& /*box*/,
                  const model::Trajectory& trajectory, const TubeOptions& o) {
  std::vector<std::vector<Sample>> runs;
  for (double factor : o.sim_mass_factors) runs.push_back(Simulate(nominal, factor, trajectory, o));

  const double half = 0.5 * nominal.geometry.stroke_m;
  Domain domain;
  const double T = trajectory.duration_s();
  for (double t0 = 0.0; t0 < T - 1e-9; t0 += o.slice_s) {
    const double t1 = std::min(T, t0 + o.slice_s);
    const detail::ReferenceRanges r = detail::RangesOf(trajectory, t0, t1);
    DomainBox b;
    b.y_m = r.y;
    b.v_m_s = r.dy;
    b.p_P_Pa = {nominal.supply_pressure_Pa, nominal.exhaust_pressure_Pa};
    b.p_N_Pa = b.p_P_Pa;
    for (const auto& run : runs)
      for (const Sample& s : run)
        if (s.t >= t0 - 1e-9 && s.t <= t1 + 1e-9) {
          Include(&b.p_P_Pa, s.p_P);
          Include(&b.p_N_Pa, s.p_N);
          Include(&b.y_m, s.y);
          Include(&b.v_m_s, s.v);
        }
    b.y_m = {std::max(-half, b.y_m.lo - o.position_margin_m),
             std::min(half, b.y_m.hi + o.position_margin_m)};
    b.v_m_s = {b.v_m_s.lo - o.velocity_margin_m_s, b.v_m_s.hi + o.velocity_margin_m_s};
    for (Range* p : {&b.p_P_Pa, &b.p_N_Pa})
      *p = {std::max(nominal.exhaust_pressure_Pa, p->lo - o.pressure_margin_Pa),
            std::min(nominal.supply_pressure_Pa, p->hi + o.pressure_margin_Pa)};
    b.ddy_ref_m_s2 = r.ddy;
    b.dddy_ref_m_s3 = r.dddy;
    domain.push_back(b);
  }
  // Drop boxes inside another (the holds repeat themselves).
  Domain kept;
  for (std::size_t i = 0; i < domain.size(); ++i) {
    bool inside = false;
    for (std::size_t j = 0; j < domain.size() && !inside; ++j)
      inside = j != i && Contains(domain[j], domain[i]) && (!Contains(domain[i], domain[j]) || j < i);
    if (!inside) kept.push_back(domain[i]);
  }
  return kept;
}

}  // namespace pneumo::synthesize
