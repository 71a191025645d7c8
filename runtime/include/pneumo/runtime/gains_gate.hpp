// The gate a gains file passes before the loop starts. The reader (model::ReadGains) has already
// checked the schema and the types; this checks that the gains are fit to drive this bench:
// finite values, a usable law (0 < alpha_m < alpha_M), the embedded model present, and - unless
// allow_unverified - a validation block that passed (`passed` true: the spec was shown to hold)
// and a certificate block that states what eq. 18 proves (`holds` true or false), each bound to
// these very gains: its `binds.sha256` must be the hash of the file's controller and model
// (model/binding.hpp), so gains edited after checking, and hand-written blocks, are refused with
// what was edited. A malformed block is a FormatError even with allow_unverified. The
// spec shown is what the gate requires; the proof is reported as it is, never merged with it
// (tuned gains often pass with no proof at all). Once the bench runs, its period must be within
// a few % of the gains' (CheckSampleTime).
#pragma once

#include <string>
#include <vector>

#include "pneumo/model/gains.hpp"

namespace pneumo::runtime {

struct GateOptions {
  bool allow_unverified{false};  // hand-tuned or edited gains: blocks and bindings not required
};

struct GateResult {
  bool accepted{};                     // validation passed and the certificate states its proof
  std::string proof;                   // what the certificate proves, in words (empty: none)
  std::vector<std::string> waived;     // what --allow-unverified let through, one line each
};

// A bench's period (a median over a window of jittery t_s) may differ from the gains' sample
// time by this fraction.
inline constexpr double kSampleTimeTolerance = 0.05;

// Everything that needs no bench, so that a refusal comes before the first hello. Throws
// model::FormatError "NAME: /json/path: what" naming the first field that fails, e.g.
// "gains.json: /validation/passed is false", "gains.json: /validation/binds: alpha_m was edited
// after validation (...)".
GateResult CheckGains(const model::Gains& gains, const std::string& name,
                      const GateOptions& options);
// Once the bench has started: "gains.json: /controller/sample_time_s: 0.005 s, but the bench
// samples every 0.004 s (...)" beyond kSampleTimeTolerance.
void CheckSampleTime(const model::Gains& gains, const std::string& name,
                     double bench_sample_time_s);
// Both.
GateResult CheckGains(const model::Gains& gains, const std::string& name,
                      double bench_sample_time_s, const GateOptions& options);

}  // namespace pneumo::runtime
