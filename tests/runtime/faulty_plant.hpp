// A plant whose sensors go bad from a given sample on (NaN, frozen, frozen y), and that can
// raise an interrupt: faults injected on the in-process bench, in simulated time.
#pragma once

#include <atomic>
#include <cstdint>
#include <limits>
#include <vector>

#include "pneumo/model/plant.hpp"
#include "pneumo/rig/virtual_rig.hpp"
#include "pneumo/runtime/in_process_bench.hpp"

namespace pneumo::runtime {

// Wraps a plant and spoils its sensors from a given sample on; can raise an interrupt.
class FaultyPlant final : public model::Plant {
 public:
  explicit FaultyPlant(model::Plant* inner) : inner_(inner) {}
  long nan_after = -1, freeze_after = -1, freeze_y_after = -1, interrupt_after = -1;
  long pressure_jump_after = -1;  // from then on p_P reads 2 bar high (a sensor offset)
  long status_after = -1;         // from then on the measurement carries status_bits
  std::uint32_t status_bits = 0;
  std::atomic<bool>* interrupt = nullptr;

  void Reset(double y_m) override {
    inner_->Reset(y_m);
    samples_ = 0;
  }
  model::Measurement Measure() override {
    model::Measurement m = inner_->Measure();
    if (freeze_after >= 0 && samples_ >= freeze_after) {
      const double t = m.t_s;
      m = frozen_;
      m.t_s = t;
    } else {
      frozen_ = m;
    }
    if (freeze_y_after >= 0 && samples_ >= freeze_y_after) {
      m.y_m = frozen_y_;
    } else {
      frozen_y_ = m.y_m;
    }
    if (nan_after >= 0 && samples_ >= nan_after) m.p_N_Pa = std::numeric_limits<double>::quiet_NaN();
    if (pressure_jump_after >= 0 && samples_ >= pressure_jump_after) m.p_P_Pa += 2e5;
    if (status_after >= 0 && samples_ >= status_after) m.status |= status_bits;
    if (interrupt && samples_ == interrupt_after) interrupt->store(true);
    ++samples_;
    return m;
  }
  void Advance(double u_V, double duration_s) override {
    inner_->Advance(u_V, duration_s);
    if (trace != nullptr) trace->push_back(inner_->true_state());
  }
  std::vector<model::State>* trace = nullptr;  // the true state after each period, when set
  model::State true_state() const override { return inner_->true_state(); }
  double time_s() const override { return inner_->time_s(); }

 private:
  model::Plant* inner_;
  model::Measurement frozen_;
  double frozen_y_ = 0.0;
  long samples_ = 0;
};

struct Rig {
  rig::VirtualRig virtual_rig{rig::DefaultRigParams(), {.seed = 5}};
  FaultyPlant plant{&virtual_rig};
  std::atomic<bool> interrupt{false};
  InProcessBench Bench(double initial_position_m = -0.125) {
    return InProcessBench(&plant, {.sample_time_s = 0.004, .initial_position_m = initial_position_m});
  }
};

}  // namespace pneumo::runtime
