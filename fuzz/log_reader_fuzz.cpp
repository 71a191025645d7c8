// libFuzzer target: the rig log reader (`pneumo.log/1`, formats.md), and what a log it accepts
// must satisfy: equal column lengths, finite values, t strictly increasing, pressures > 0, and
// that writing it and reading it back gives the same values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/log_io.hpp"

namespace {

using pneumo::model::RigLog;

void CheckColumn(const std::vector<double>& column, std::size_t rows, bool optional) {
  FUZZ_REQUIRE(column.size() == rows || (optional && column.empty()));
  for (const double x : column) FUZZ_REQUIRE(std::isfinite(x));
}

void CheckLog(const RigLog& log) {
  const std::size_t rows = log.size();
  FUZZ_REQUIRE(rows > 0);
  for (const auto* c : {&log.t_s, &log.u_V, &log.p_P_Pa, &log.p_N_Pa, &log.y_m})
    CheckColumn(*c, rows, false);
  for (const auto* c : {&log.v_m_s, &log.a_m_s2, &log.y_ref_m}) CheckColumn(*c, rows, true);
  for (std::size_t i = 1; i < rows; ++i) FUZZ_REQUIRE(log.t_s[i] > log.t_s[i - 1]);
  for (std::size_t i = 0; i < rows; ++i) FUZZ_REQUIRE(log.p_P_Pa[i] > 0.0 && log.p_N_Pa[i] > 0.0);
  for (const auto* m : {&log.mass_kg, &log.supply_pressure_Pa, &log.exhaust_pressure_Pa,
                        &log.temperature_K, &log.sample_time_s})
    FUZZ_REQUIRE(!m->has_value() || std::isfinite(**m));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  RigLog log;
  try {
    log = pneumo::model::ParseLog(text, "fuzz.csv");
  } catch (const pneumo::model::FormatError&) {
    return 0;
  }
  CheckLog(log);
  // What the writer writes, the reader reads back, value for value.
  const RigLog again = pneumo::model::ParseLog(pneumo::model::FormatLog(log), "fuzz-again.csv");
  FUZZ_REQUIRE(again.t_s == log.t_s && again.u_V == log.u_V && again.p_P_Pa == log.p_P_Pa &&
               again.p_N_Pa == log.p_N_Pa && again.y_m == log.y_m && again.v_m_s == log.v_m_s &&
               again.a_m_s2 == log.a_m_s2 && again.y_ref_m == log.y_ref_m);
  return 0;
}
