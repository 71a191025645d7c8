// libFuzzer target: the flow-bench reader (`pneumo.flow/1`, formats.md), and what a file it
// accepts must satisfy: equal column lengths, finite values, pressures > 0, and that writing it
// and reading it back gives the same values.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "pneumo/model/errors.hpp"
#include "pneumo/model/flow_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pneumo::model::FlowMeasurements flow;
  try {
    flow = pneumo::model::ParseFlow(text, "fuzz.csv");
  } catch (const pneumo::model::FormatError&) {
    return 0;
  }
  const std::size_t rows = flow.size();
  FUZZ_REQUIRE(rows > 0);
  FUZZ_REQUIRE(flow.p_Pa.size() == rows && flow.qm_kg_per_s.size() == rows);
  for (std::size_t i = 0; i < rows; ++i) {
    FUZZ_REQUIRE(std::isfinite(flow.u_V[i]) && std::isfinite(flow.qm_kg_per_s[i]));
    FUZZ_REQUIRE(std::isfinite(flow.p_Pa[i]) && flow.p_Pa[i] > 0.0);
  }
  const auto again = pneumo::model::ParseFlow(pneumo::model::FormatFlow(flow), "fuzz-again.csv");
  FUZZ_REQUIRE(again.u_V == flow.u_V && again.p_Pa == flow.p_Pa &&
               again.qm_kg_per_s == flow.qm_kg_per_s);
  return 0;
}
