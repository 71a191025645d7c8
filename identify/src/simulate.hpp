// Fit figures: the pressure equations driven by the measured u, y, v, and the prediction of the
// position a horizon ahead from the measured state (private).
#pragma once

#include "dataset.hpp"

namespace pneumo::identify::detail {

// RK4 steps per sample interval: enough that h lambda <= 1 for the fastest local rate of the
// model (pressure: k r T |dq/dp| / V + k S |v| / V; mechanics: the pneumatic natural
// frequency), and steps no longer than max_step_s.
std::vector<unsigned char> Substeps(const PreparedLog& log, const model::Model& m,
                                    double max_step_s);

// Pressures from the measured ones at the first sample, RK4 with steps <= step_s, u held over
// each sample interval, y and v between samples from DrivenMotionAt.
void SimulateDrivenPressures(const model::Model& m, const PreparedLog& log, double step_s,
                             std::vector<double>* p_P, std::vector<double>* p_N);

// Fit % of y(t + horizon) predicted by the model with sticking Coulomb friction (the model as
// synthesis and validation use it), started every horizon / 4 from the measured state (stuck
// when nearly at rest and friction holds it), with the log's u.
double PositionPredictionFit(const model::Model& m, double mass_kg, const PreparedLog& log,
                             double horizon_s, double step_s);

}  // namespace pneumo::identify::detail
