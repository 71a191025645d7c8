#include "run_codec.hpp"

#include <cstdint>

namespace pneumo::validate::detail {
namespace {

// A member added to Metrics must travel too: EncodeShare and DecodeShare list each one.
static_assert(sizeof(Metrics) == 10 * sizeof(double) + sizeof(std::size_t), "update the codec");

void PutFloats(std::string* out, const std::vector<float>& v) {
  Put<std::uint64_t>(out, v.size());
  out->append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
}

std::vector<float> GetFloats(Reader* in) {
  std::vector<float> v(in->Count());
  for (float& x : v) x = in->Get<float>();
  return v;
}

}  // namespace

void PutRunResult(std::string* out, const RunResult& r) {
  const Metrics& m = r.metrics;
  for (double x : {m.max_error_moves_m, m.max_error_m, m.steady_state_error_m, m.rms_error_m, m.du_rms_V,
                   m.u_total_variation_V_per_s, m.vibration_rms_m_s, m.saturated_fraction,
                   m.time_to_2sliding_s, m.sliding_fraction})
    Put<double>(out, x);
  Put<std::uint64_t>(out, m.samples);
  Put<std::uint8_t>(out, r.stopped_at_end_stop ? 1 : 0);
}

RunResult GetRunResult(Reader* in) {
  RunResult r;
  Metrics& m = r.metrics;
  for (double* x : {&m.max_error_moves_m, &m.max_error_m, &m.steady_state_error_m, &m.rms_error_m,
                    &m.du_rms_V, &m.u_total_variation_V_per_s, &m.vibration_rms_m_s,
                    &m.saturated_fraction, &m.time_to_2sliding_s, &m.sliding_fraction})
    *x = in->Get<double>();
  m.samples = in->Count();
  r.stopped_at_end_stop = in->Get<std::uint8_t>() == 1;
  return r;
}

std::string EncodeShare(const Share& s) {
  std::string out;
  Put<std::uint8_t>(&out, s.ok ? 1 : 0);
  if (!s.ok) {
    Put<std::uint64_t>(&out, s.error.size());
    out += s.error;
    return out;
  }
  Put<std::int32_t>(&out, s.threads);
  Put<std::uint64_t>(&out, s.positions.size());
  for (std::size_t k = 0; k < s.positions.size(); ++k) {
    Put<std::uint64_t>(&out, s.positions[k]);
    PutRunResult(&out, s.results[k]);
  }
  Put<std::uint64_t>(&out, s.trace_positions.size());
  for (std::size_t k = 0; k < s.trace_positions.size(); ++k) {
    Put<std::uint64_t>(&out, s.trace_positions[k]);
    PutFloats(&out, s.traces[k].error_m);
    PutFloats(&out, s.traces[k].u_V);
  }
  return out;
}

Share DecodeShare(const std::string& bytes) {
  Reader in(bytes);
  Share s;
  s.ok = in.Get<std::uint8_t>() == 1;
  if (!s.ok) {
    s.error = in.Text(in.Count());
    return s;
  }
  s.threads = in.Get<std::int32_t>();
  const std::size_t n = in.Count();
  for (std::size_t k = 0; k < n; ++k) {
    s.positions.push_back(in.Count());
    const RunResult r = GetRunResult(&in);
    s.results.push_back(r);
  }
  const std::size_t t = in.Count();
  for (std::size_t k = 0; k < t; ++k) {
    s.trace_positions.push_back(in.Count());
    CompactTrace trace;
    trace.error_m = GetFloats(&in);
    trace.u_V = GetFloats(&in);
    s.traces.push_back(std::move(trace));
  }
  return s;
}

}  // namespace pneumo::validate::detail
