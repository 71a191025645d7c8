#include "pneumo/validate/sampling.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "pneumo/rig/random.hpp"

namespace pneumo::validate {
namespace {

// Streams of the master seed: samples use their index; the Latin hypercube's permutations use
// this one, far above any index.
constexpr std::uint64_t kStrataStream = 0xFFFF'FFFF'0000'0001ull;

}  // namespace

const std::array<const char*, kFactorCount>& FactorNames() {
  static const std::array<const char*, kFactorCount> names = {
      "mass", "viscous", "dry_friction", "phi_P", "phi_N", "psi_P", "psi_N"};
  return names;
}

Factors HalfWidths(const model::UncertaintyBox& box) {
  return {box.mass_rel, box.viscous_rel, box.dry_friction_rel, box.phi_rel,
          box.phi_rel,  box.psi_rel,     box.psi_rel};
}

Factors ToFactors(const model::Perturbation& p) {
  return {p.mass, p.viscous, p.dry_friction, p.phi_P, p.phi_N, p.psi_P, p.psi_N};
}

model::Perturbation FromFactors(const Factors& f) {
  return {.mass = f[0], .viscous = f[1], .dry_friction = f[2], .phi_P = f[3], .phi_N = f[4],
          .psi_P = f[5], .psi_N = f[6]};
}

model::Perturbation FromUnit(const model::UncertaintyBox& box, const Factors& z) {
  const Factors r = HalfWidths(box);
  Factors f{};
  for (std::size_t d = 0; d < kFactorCount; ++d) f[d] = 1.0 + r[d] * std::clamp(z[d], -1.0, 1.0);
  model::Perturbation p = FromFactors(f);
  p.phi_P_offset_kg_per_s = box.phi_abs_kg_per_s * std::clamp(z[kPhiP], -1.0, 1.0);
  p.phi_N_offset_kg_per_s = box.phi_abs_kg_per_s * std::clamp(z[kPhiN], -1.0, 1.0);
  return p;
}

Factors ToUnit(const model::UncertaintyBox& box, const model::Perturbation& p) {
  const Factors r = HalfWidths(box), f = ToFactors(p);
  Factors z{};
  // Clamped: a corner's (1 + r - 1) / r may round to just above 1.
  for (std::size_t d = 0; d < kFactorCount; ++d)
    z[d] = r[d] > 0.0 ? std::clamp((f[d] - 1.0) / r[d], -1.0, 1.0) : 0.0;
  // A box with only an absolute leakage bound: the offsets carry the phi coordinates.
  const double a = box.phi_abs_kg_per_s;
  if (r[kPhiP] == 0.0 && a > 0.0) z[kPhiP] = std::clamp(p.phi_P_offset_kg_per_s / a, -1.0, 1.0);
  if (r[kPhiN] == 0.0 && a > 0.0) z[kPhiN] = std::clamp(p.phi_N_offset_kg_per_s / a, -1.0, 1.0);
  return z;
}

SamplingMethod ParseSamplingMethod(const std::string& name) {
  if (name == "uniform") return SamplingMethod::kUniform;
  if (name == "lhs") return SamplingMethod::kLatinHypercube;
  throw std::invalid_argument("sampling method: expected \"uniform\" or \"lhs\", found \"" + name +
                              "\"");
}

std::string ToString(SamplingMethod method) {
  return method == SamplingMethod::kUniform ? "uniform" : "lhs";
}

std::string ToString(SampleKind kind) {
  switch (kind) {
    case SampleKind::kNominal: return "nominal";
    case SampleKind::kCorner: return "corner";
    case SampleKind::kRandom: return "random";
  }
  return "?";
}

std::uint64_t SampleSeed(std::uint64_t seed, std::size_t index) {
  return rig::DeriveSeed(seed, static_cast<std::uint64_t>(index));
}

SamplePlan::SamplePlan(const model::UncertaintyBox& box, const SamplingOptions& options)
    : box_(box), options_(options), corners_(options.include_corners ? kCornerCount : 0) {
  if (options_.method != SamplingMethod::kLatinHypercube || options_.random_runs == 0) return;
  // One permutation of the strata 0 .. n-1 per factor (Fisher-Yates with our own uniform draw,
  // so that the plan does not depend on the standard library's distributions).
  const std::size_t n = options_.random_runs;
  std::mt19937_64 rng(rig::DeriveSeed(options_.seed, kStrataStream));
  std::vector<std::uint32_t> perm(n);
  strata_.assign(n, {});
  for (std::size_t d = 0; d < kFactorCount; ++d) {
    std::iota(perm.begin(), perm.end(), 0u);
    for (std::size_t i = n - 1; i > 0; --i) {
      const auto j = static_cast<std::size_t>(rig::Uniform(&rng, 0.0, static_cast<double>(i + 1)));
      std::swap(perm[i], perm[std::min(j, i)]);
    }
    for (std::size_t i = 0; i < n; ++i) strata_[i][d] = perm[i];
  }
}

Sample SamplePlan::At(std::size_t index) const {
  if (index >= size())
    throw std::out_of_range("sample " + std::to_string(index) + " is outside the plan of " +
                            std::to_string(size()) + " samples");
  Sample s;
  s.index = index;
  std::mt19937_64 rng(SampleSeed(options_.seed, index));
  Factors z{};  // unit coordinates in [-1, 1]
  if (index == 0) {
    s.kind = SampleKind::kNominal;
  } else if (index <= corners_) {
    s.kind = SampleKind::kCorner;
    const std::size_t bits = index - 1;
    for (std::size_t d = 0; d < kFactorCount; ++d) z[d] = (bits >> d) & 1u ? 1.0 : -1.0;
  } else {
    s.kind = SampleKind::kRandom;
    const std::size_t r = index - 1 - corners_;
    for (std::size_t d = 0; d < kFactorCount; ++d) {
      const double jitter = rig::Uniform(&rng, 0.0, 1.0);
      const double unit = options_.method == SamplingMethod::kUniform
                              ? jitter
                              : (strata_[r][d] + jitter) / static_cast<double>(options_.random_runs);
      z[d] = 2.0 * unit - 1.0;
    }
  }
  s.perturbation = FromUnit(box_, z);
  s.sensor_seed = rng();  // drawn after the factors: the same for any thread count
  return s;
}

}  // namespace pneumo::validate
