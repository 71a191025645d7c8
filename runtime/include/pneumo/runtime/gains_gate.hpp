// The gate a gains file passes before the loop starts. The reader (model::ReadGains) has already
// checked the schema and the types; this checks that the gains are fit to drive this bench:
// finite values, a usable law (0 < alpha_m < alpha_M), the sample time equal to the bench's, the
// embedded model present, and - unless allow_unverified - a validation block that passed
// (`passed` or `pass` true: the spec was shown to hold) and a certificate block that states what
// eq. 18 proves (`holds` true or false). The spec shown is what the gate requires; the proof is
// reported as it is, never merged with it (tuned gains often pass with no proof at all).
#pragma once

#include <string>
#include <vector>

#include "pneumo/model/gains.hpp"

namespace pneumo::runtime {

struct GateOptions {
  bool allow_unverified{false};  // hand-tuned gains: certificate and validation not required
};

struct GateResult {
  bool verified{};                     // validation passed and the certificate states its proof
  std::string proof;                   // what the certificate proves, in words (empty: none)
  std::vector<std::string> waived;     // what --allow-unverified let through, one line each
};

// Throws model::FormatError "NAME: /json/path: what" naming the first field that fails, e.g.
// "gains.json: /validation/passed is false" or "gains.json: /controller/sample_time_s: 0.005 s,
// but the bench samples every 0.004 s".
GateResult CheckGains(const model::Gains& gains, const std::string& name,
                      double bench_sample_time_s, const GateOptions& options);

}  // namespace pneumo::runtime
