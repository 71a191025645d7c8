// Which plants a Monte Carlo run meets: points of the uncertainty box, each with its own seed.
//
// The box has 7 factors (model::Perturbation): mass, viscous, dry friction, phi_P, phi_N, psi_P,
// psi_N, each in [1 - r, 1 + r] for its relative bound r. The box's absolute leakage bound a
// (phi_abs_kg_per_s) rides on the phi coordinates: at unit coordinate z a chamber's leakage is
// (1 + r z) phi + a z, so the corners reach r |phi| + a where phi > 0 and a box with a = 0 plans
// exactly as before. A plan is, by sample index:
//   0                  the nominal plant (every factor 1),
//   1 ... 128          the 2^7 corners (bit d of index - 1 set: factor d at 1 + r, else 1 - r),
//   129 ...            `random_runs` points drawn uniformly or by Latin hypercube.
// Sample i draws everything it needs (its jitter, its sensor seed) from its own generator seeded
// from (seed, i), so a sample is the same whatever thread runs it and can be replayed alone.
// Latin hypercube: the strata are one permutation per factor, drawn from (seed, a stream of its
// own) before any sample: a sample then depends on (seed, random_runs, i).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pneumo/model/box.hpp"

namespace pneumo::validate {

inline constexpr std::size_t kFactorCount = 7;
inline constexpr std::size_t kCornerCount = std::size_t{1} << kFactorCount;
using Factors = std::array<double, kFactorCount>;
inline constexpr std::size_t kPhiP = 3, kPhiN = 4;  // the phi factors' places in Factors

// Names of the factors, in the order of Factors: "mass", "viscous", "dry_friction", "phi_P",
// "phi_N", "psi_P", "psi_N".
const std::array<const char*, kFactorCount>& FactorNames();

// The relative half-widths r of each factor in `box`.
Factors HalfWidths(const model::UncertaintyBox& box);
Factors ToFactors(const model::Perturbation& p);
model::Perturbation FromFactors(const Factors& f);
// Coordinates in [-1, 1]^7 (factor = 1 + r z, leakage offset a z) and back; a factor with r = 0
// maps to z = 0 (the phi ones to their offset / a when a > 0).
model::Perturbation FromUnit(const model::UncertaintyBox& box, const Factors& z);
Factors ToUnit(const model::UncertaintyBox& box, const model::Perturbation& p);

enum class SamplingMethod { kUniform, kLatinHypercube };
// "uniform" / "lhs"; throws std::invalid_argument naming the value otherwise.
SamplingMethod ParseSamplingMethod(const std::string& name);
std::string ToString(SamplingMethod method);

enum class SampleKind { kNominal, kCorner, kRandom };
std::string ToString(SampleKind kind);

struct SamplingOptions {
  std::size_t random_runs{1000};
  std::uint64_t seed{1};
  SamplingMethod method{SamplingMethod::kLatinHypercube};
  bool include_corners{true};  // false only for tests that need few runs
};

struct Sample {
  std::size_t index{};
  SampleKind kind{SampleKind::kNominal};
  model::Perturbation perturbation;
  std::uint64_t sensor_seed{};
};

class SamplePlan {
 public:
  SamplePlan(const model::UncertaintyBox& box, const SamplingOptions& options);

  std::size_t size() const { return 1 + corners_ + options_.random_runs; }
  // Throws std::out_of_range for index >= size().
  Sample At(std::size_t index) const;
  const model::UncertaintyBox& box() const { return box_; }
  const SamplingOptions& options() const { return options_; }

 private:
  model::UncertaintyBox box_;
  SamplingOptions options_;
  std::size_t corners_{};
  std::vector<std::array<std::uint32_t, kFactorCount>> strata_;  // Latin hypercube only
};

// The seed of sample `index` of a plan with master seed `seed` (splitmix64, as rig::DeriveSeed).
std::uint64_t SampleSeed(std::uint64_t seed, std::size_t index);

}  // namespace pneumo::validate
