// Helpers of the runtime tests: working hand-tuned gains on the paper's model.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "pneumo/model/gains.hpp"
#include "support/gains_blocks.hpp"
#include "support/paper_model.hpp"
#include "support/test_dir.hpp"

namespace pneumo::test {

// alpha_m = 20, alpha_M = 80 m/s^3, lambda = 30 /s at 4 ms: track the paper trajectory well on
// the virtual rig. No certificate, no validation: they need --allow-unverified.
inline model::Gains HandTunedGains() {
  model::Gains g;
  g.controller = {.law = "twisting", .alpha_m = 20.0, .alpha_M = 80.0, .lambda_per_s = 30.0,
                  .sample_time_s = 0.004, .u_max_V = 10.0};
  g.model = PaperModel();
  return g;
}

// The same with a certificate and a passed validation, both bound to these gains.
inline model::Gains CertifiedGains() { return WithBoundBlocks(HandTunedGains()); }

inline std::filesystem::path TestDir() { return FreshTestDir("pneumo_runtime"); }

}  // namespace pneumo::test
