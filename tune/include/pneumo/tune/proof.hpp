// The proof for gains chosen by simulation: the largest fraction of the box on which eq. 18
// holds for them with certified bounds (synthesize::Certify), by bisection. Reported as it is:
// 0 when it holds nowhere, not even on the nominal model.
#pragma once

#include <cstddef>

#include "pneumo/model/box.hpp"
#include "pneumo/model/gains.hpp"
#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::tune {

struct Proof {
  double box_fraction{};               // largest proven fraction; 0 when none
  bool holds{};                        // eq. 18 and |u| <= u_max hold at box_fraction
  synthesize::Certificate certificate; // at box_fraction (at 0, failing, when none holds)
  std::size_t certifications{};        // Certify calls made
};

// The domain of the proof for tuned gains: the paper's state box, or the tube around the
// trajectory whose pressures come from nominal closed loops of these gains at the box's
// extreme and nominal masses.
synthesize::Domain ProofDomain(synthesize::DomainKind kind, const model::Model& nominal,
                               const model::UncertaintyBox& box,
                               const model::Trajectory& trajectory,
                               const model::ControllerSettings& gains);

// `tolerance`: the bisection stops when the bracket is narrower.
Proof LargestProvenFraction(const model::Model& nominal, const model::UncertaintyBox& box,
                            const synthesize::Domain& domain,
                            const model::ControllerSettings& gains,
                            const synthesize::BoundsOptions& options, double tolerance = 0.01);

}  // namespace pneumo::tune
