// libFuzzer target: the bench datagram decoder (`pneumo.bench/1`). Any bytes either decode or
// are refused with a status; a decoded datagram holds finite numbers and encodes back to the
// same bytes (the command's reserved word as 0).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_support.hpp"
#include "pneumo/model/bench_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace m = pneumo::model;
  const std::span<const std::uint8_t> bytes(data, size);

  m::BenchMeasurement meas;
  if (m::DecodeMeasurement(bytes, &meas) == m::DecodeStatus::kOk) {
    FUZZ_REQUIRE(size == m::kMeasurementDatagramBytes);
    const m::Measurement& x = meas.measurement;
    FUZZ_REQUIRE(std::isfinite(x.t_s) && std::isfinite(x.p_P_Pa) && std::isfinite(x.p_N_Pa) &&
                 std::isfinite(x.y_m) && std::isfinite(x.v_m_s));
    m::MeasurementDatagram out;
    m::EncodeMeasurement(meas, &out);
    FUZZ_REQUIRE(std::equal(out.begin(), out.end(), bytes.begin()));
  }

  m::BenchCommand command;
  if (m::DecodeCommand(bytes, &command) == m::DecodeStatus::kOk) {
    FUZZ_REQUIRE(size == m::kCommandDatagramBytes);
    FUZZ_REQUIRE(std::isfinite(command.u_V));
    m::CommandDatagram out;
    m::EncodeCommand(command, &out);
    FUZZ_REQUIRE(std::equal(out.begin(), out.begin() + 20, bytes.begin()));
    FUZZ_REQUIRE(std::all_of(out.begin() + 20, out.end(), [](std::uint8_t b) { return b == 0; }));
  }
  return 0;
}
