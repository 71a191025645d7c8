#include "metrics_output.hpp"

#include <cstdio>

namespace pneumo::apps {

nlohmann::json MetricsToJson(const validate::Metrics& m) {
  return {{"max_error_moves_m", m.max_error_moves_m},
          {"max_error_m", m.max_error_m},
          {"steady_state_error_m", m.steady_state_error_m},
          {"rms_error_m", m.rms_error_m},
          {"du_rms_V", m.du_rms_V},
          {"u_total_variation_V_per_s", m.u_total_variation_V_per_s},
          {"vibration_rms_m_s", m.vibration_rms_m_s},
          {"saturated_fraction", m.saturated_fraction},
          {"samples", m.samples}};
}

void PrintMetrics(const validate::Metrics& m) {
  std::printf("  max |e| during moves   %9.3f mm\n", m.max_error_moves_m * 1e3);
  std::printf("  max |e| overall        %9.3f mm\n", m.max_error_m * 1e3);
  std::printf("  steady-state |e|       %9.1f um  (worst hold, mean over its last 0.5 s)\n",
              m.steady_state_error_m * 1e6);
  std::printf("  RMS e                  %9.3f mm\n", m.rms_error_m * 1e3);
  std::printf("  input: RMS du          %9.3f V per sample\n", m.du_rms_V);
  std::printf("  input: TV(u)           %9.1f V/s\n", m.u_total_variation_V_per_s);
  std::printf("  vibration (>10 Hz)     %9.3f mm/s RMS of v - v_ref\n", m.vibration_rms_m_s * 1e3);
  std::printf("  saturated              %9.1f %% of samples\n", m.saturated_fraction * 100.0);
}

}  // namespace pneumo::apps
