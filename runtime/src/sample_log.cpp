#include "pneumo/runtime/sample_log.hpp"

#include <pthread.h>
#include <sched.h>

#include <bit>
#include <chrono>

namespace pneumo::runtime {

SampleLog::SampleLog(std::size_t ring_capacity, std::size_t expected_records)
    : ring_(std::bit_ceil(std::max<std::size_t>(ring_capacity, 2))), mask_(ring_.size() - 1) {
  for (auto* column : {&log_.t_s, &log_.u_V, &log_.p_P_Pa, &log_.p_N_Pa, &log_.y_m, &log_.v_m_s,
                       &log_.y_ref_m, &lag_, &latency_}) {
    column->reserve(expected_records);
  }

}

SampleLog::~SampleLog() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

void SampleLog::StartDrain() {
  if (!thread_.joinable()) thread_ = std::thread([this] { DrainLoop(); });
}

bool SampleLog::Push(const LogRecord& record) noexcept {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) return false;
  ring_[head & mask_] = record;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

void SampleLog::DrainOnce() {
  const std::size_t head = head_.load(std::memory_order_acquire);
  std::size_t tail = tail_.load(std::memory_order_relaxed);
  for (; tail != head; ++tail) {
    const LogRecord& r = ring_[tail & mask_];
    log_.t_s.push_back(r.t_s);
    log_.u_V.push_back(r.u_V);
    log_.p_P_Pa.push_back(r.p_P_Pa);
    log_.p_N_Pa.push_back(r.p_N_Pa);
    log_.y_m.push_back(r.y_m);
    log_.v_m_s.push_back(r.v_m_s);
    log_.y_ref_m.push_back(r.y_ref_m);
    lag_.push_back(r.command_lag_samples);
    latency_.push_back(r.latency_us);
  }
  tail_.store(tail, std::memory_order_release);
}

void SampleLog::DrainLoop() {
  // Under --rt the loop's SCHED_FIFO is inherited; the drain thread must not compete with it.
  sched_param normal{};
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  while (!stop_.load(std::memory_order_acquire)) {
    DrainOnce();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

model::RigLog SampleLog::Finish() {
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  DrainOnce();  // whatever the loop pushed after the thread's last pass
  log_.extra_columns.push_back({"command_lag[samples]", std::move(lag_)});
  log_.extra_columns.push_back({"latency[us]", std::move(latency_)});
  return std::move(log_);
}

}  // namespace pneumo::runtime
