// Seeds and uniform numbers for the rig's experiments, fully specified (mt19937_64 and
// splitmix64 are exact algorithms), so a seed gives the same file with any standard library.
#pragma once

#include <cstdint>
#include <random>

namespace pneumo::rig {

// An independent seed for stream `stream` of an experiment with seed `seed` (splitmix64).
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Uniform in [lo, hi) from the top 53 bits of one draw.
inline double Uniform(std::mt19937_64* rng, double lo, double hi) {
  const double unit = static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
}

// Seed streams used by the experiments.
inline constexpr std::uint64_t kReferenceStream = 1;
inline constexpr std::uint64_t kPrbsStream = 2;
inline constexpr std::uint64_t kSensorStream = 3;
inline constexpr std::uint64_t kFlowBenchStreamP = 4;
inline constexpr std::uint64_t kFlowBenchStreamN = 5;

}  // namespace pneumo::rig
