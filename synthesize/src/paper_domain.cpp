// The paper's state box (section IV), with the reference's derivative ranges.
#include <algorithm>
#include <cmath>

#include "pneumo/synthesize/domain.hpp"
#include "reference_ranges.hpp"

namespace pneumo::synthesize {

Domain PaperDomain(const model::Model& model, const model::Trajectory& trajectory) {
  DomainBox box;
  box.p_P_Pa = {model.exhaust_pressure_Pa, model.supply_pressure_Pa};
  box.p_N_Pa = box.p_P_Pa;
  const double y = 0.4 * model.geometry.stroke_m;  // +-0.2 m of the paper's 0.5 m stroke
  box.y_m = {-y, y};
  box.v_m_s = {-1.0, 1.0};
  const detail::ReferenceRanges r =
      detail::RangesOf(trajectory, 0.0, trajectory.duration_s());
  box.ddy_ref_m_s2 = r.ddy;
  box.dddy_ref_m_s3 = r.dddy;
  return {box};
}

}  // namespace pneumo::synthesize
