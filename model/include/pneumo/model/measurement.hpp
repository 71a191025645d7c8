// What the bench's sensors report at one sample (also the payload of a pneumo.bench/1 datagram).
#pragma once

#include <cstdint>

namespace pneumo::model {

// Status bits, as in formats.md's bench link.
inline constexpr std::uint32_t kStatusEndStop = 1u << 0;
inline constexpr std::uint32_t kStatusSensorFault = 1u << 1;
inline constexpr std::uint32_t kStatusWatchdog = 1u << 2;

struct Measurement {
  double t_s{};
  double p_P_Pa{};
  double p_N_Pa{};
  double y_m{};
  double v_m_s{};
  std::uint32_t status{};
};

}  // namespace pneumo::model
