// The logger: the loop pushes one record per sample into a preallocated single-producer /
// single-consumer ring (no lock, no allocation); a thread drains it every few milliseconds into
// columns reserved up front, and Finish() turns them into a `pneumo.log/1` log after the last
// record, whether the run completed, tripped or was interrupted.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#include "pneumo/model/log_io.hpp"

namespace pneumo::runtime {

struct LogRecord {
  double t_s{};
  double u_V{};
  double p_P_Pa{};
  double p_N_Pa{};
  double y_m{};
  double v_m_s{};
  double y_ref_m{};
  double command_lag_samples{};  // n - 1 - applied_seq; -1 when the bench does not say
  double latency_us{};           // measurement arrival -> command sent, on the bench's clock
};

class SampleLog {
 public:
  // `ring_capacity` records between drains (rounded up to a power of two); `expected_records`
  // are reserved in the columns so that the drain thread does not reallocate either.
  SampleLog(std::size_t ring_capacity, std::size_t expected_records);
  ~SampleLog();
  SampleLog(const SampleLog&) = delete;
  SampleLog& operator=(const SampleLog&) = delete;

  void StartDrain();  // starts the drain thread
  // Loop side: false when the ring is full (the record is lost; the caller trips).
  [[nodiscard]] bool Push(const LogRecord& record) noexcept;
  // Stops the drain thread after a final drain; returns the columns (metadata left empty), the
  // lag and latency as extra columns "command_lag[samples]" and "latency[us]".
  model::RigLog Finish();

  std::size_t drained() const { return log_.t_s.size(); }

 private:
  void DrainOnce();
  void DrainLoop();

  std::vector<LogRecord> ring_;
  std::size_t mask_;
  alignas(64) std::atomic<std::size_t> head_{0};  // written by the loop
  alignas(64) std::atomic<std::size_t> tail_{0};  // written by the drain thread
  std::atomic<bool> stop_{false};
  std::thread thread_;
  model::RigLog log_;
  std::vector<double> lag_, latency_;
};

}  // namespace pneumo::runtime
