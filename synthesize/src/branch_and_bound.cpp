#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <queue>
#include <thread>
#include <utility>
#include <vector>

#include "search.hpp"

namespace pneumo::synthesize::detail {

Vars<Interval> ToIntervals(const PointBox& box) {
  Vars<Interval> x;
  for (int d = 0; d < kDims; ++d) x[d] = Interval(box[d][0], box[d][1]);
  return x;
}

Vars<double> Midpoint(const PointBox& box) {
  Vars<double> x{};
  for (int d = 0; d < kDims; ++d) x[d] = 0.5 * (box[d][0] + box[d][1]);
  return x;
}

namespace {

struct Node {
  double upper;
  PointBox box;
  bool operator<(const Node& other) const { return upper < other.upper; }
};

bool Converged(double upper, double lower, double tolerance) {
  if (!std::isfinite(upper)) return false;
  return upper - lower <= tolerance * std::abs(upper) + 1e-12 * (1.0 + std::abs(upper));
}

// The best value found and where: offered in a fixed order, so ties and equal values resolve
// the same way on any thread count.
struct Incumbent {
  double value;
  Vars<double> point;
  void Offer(double v, const Vars<double>& x) {
    if (v > value) value = v, point = x;
  }
};

// Runs f(0 .. n-1) on `threads` threads (this one and threads - 1 kept waiting between rounds),
// returning when every call has returned.
class RoundPool {
 public:
  explicit RoundPool(int threads) {
    for (int i = 1; i < threads; ++i) helpers_.emplace_back([this] { Help(); });
  }
  ~RoundPool() {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
      ++round_;
    }
    wake_.notify_all();
    for (auto& t : helpers_) t.join();
  }
  RoundPool(const RoundPool&) = delete;
  RoundPool& operator=(const RoundPool&) = delete;

  void Run(std::size_t n, const std::function<void(std::size_t)>& f) {
    {
      const std::lock_guard lock(mutex_);
      f_ = &f, n_ = n, next_ = 0, busy_ = helpers_.size();
      ++round_;
    }
    wake_.notify_all();
    Drain();
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return busy_ == 0; });
  }

 private:
  void Drain() {
    for (std::size_t i = next_++; i < n_; i = next_++) (*f_)(i);
  }
  void Help() {
    std::size_t seen = 0;
    for (;;) {
      {
        std::unique_lock lock(mutex_);
        wake_.wait(lock, [&] { return round_ != seen; });
        seen = round_;
        if (stop_) return;
      }
      Drain();
      const std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::size_t round_{0}, busy_{0}, n_{0};
  std::atomic<std::size_t> next_{0};
  const std::function<void(std::size_t)>* f_{nullptr};
  bool stop_{false};
};

// The branching rule: bisect the dimension along which the function varies most at the box's
// midpoint (largest of |f(lo) - f(mid)|, |f(hi) - f(mid)| with the others at the midpoint, a
// smear-like score), plus a small multiple of the width relative to the domain's extent so that
// no dimension is starved. Dimensions the function does not depend on are then not bisected
// (B_bar depends on the mass only), which is what makes the tight bounds cheap.
class Splitter {
 public:
  Splitter(const std::vector<PointBox>& boxes, const std::function<double(const Vars<double>&)>& f)
      : f_(&f) {
    for (int d = 0; d < kDims; ++d) {
      double lo = boxes.front()[d][0], hi = boxes.front()[d][1];
      for (const auto& b : boxes) lo = std::min(lo, b[d][0]), hi = std::max(hi, b[d][1]);
      scale_[d] = hi > lo ? 1.0 / (hi - lo) : 0.0;
    }
  }
  std::pair<PointBox, PointBox> Split(const PointBox& box) const {
    const Vars<double> mid = Midpoint(box);
    const double f_mid = (*f_)(mid);
    int best = -1;
    double best_score = -1.0;
    for (int d = 0; d < kDims; ++d) {
      const double relative_width = (box[d][1] - box[d][0]) * scale_[d];
      if (!(relative_width > 0.0)) continue;
      Vars<double> x = mid;
      x[d] = box[d][0];
      const double f_lo = (*f_)(x);
      x[d] = box[d][1];
      const double f_hi = (*f_)(x);
      double variation = std::max(std::abs(f_lo - f_mid), std::abs(f_hi - f_mid));
      if (!std::isfinite(variation)) variation = 0.0;
      const double score = variation + 1e-3 * (std::abs(f_mid) + 1e-300) * relative_width;
      if (score > best_score) best_score = score, best = d;
    }
    if (best < 0) best = 0;
    PointBox left = box, right = box;
    const double m = 0.5 * (box[best][0] + box[best][1]);
    left[best][1] = m;
    right[best][0] = m;
    return {left, right};
  }

 private:
  const std::function<double(const Vars<double>&)>* f_;
  std::array<double, kDims> scale_{};
};

}  // namespace

// Synchronous best-first branch and bound: each round splits the kRound boxes of largest upper
// bound (a fixed number, not one per thread) and evaluates their children in parallel, then
// takes the children's values and bounds in their order. The result (bounds, argmax, boxes
// counted against max_boxes) is therefore the same on any number of threads.
MaximizeResult Maximize(const MaximizeProblem& problem, const std::vector<PointBox>& boxes,
                        const MaximizeOptions& options, const MaximizeResult& start) {
  constexpr std::size_t kRound = 32;
  MaximizeResult result;
  if (boxes.empty()) return result;
  const Splitter splitter(boxes, problem.value);
  Incumbent incumbent{start.lower, start.argmax};
  std::size_t evaluations = 0;
  struct Child {
    Node node;
    Vars<double> mid;
    double value;
  };
  const auto evaluate = [&](const PointBox& box) {
    const Vars<double> mid = Midpoint(box);
    return Child{{problem.upper(ToIntervals(box)), box}, mid, problem.value(mid)};
  };
  RoundPool pool(std::max(1, options.threads));
  std::priority_queue<Node> queue;
  {
    std::vector<Child> first(boxes.size());
    pool.Run(boxes.size(), [&](std::size_t i) { first[i] = evaluate(boxes[i]); });
    for (const Child& c : first) incumbent.Offer(c.value, c.mid), queue.push(c.node);
    evaluations += boxes.size();
  }
  std::vector<Node> parents;
  std::vector<Child> children;
  bool converged = false;
  for (;;) {
    while (!queue.empty() && queue.top().upper <= incumbent.value) queue.pop();  // nothing to prove
    if (queue.empty() || Converged(queue.top().upper, incumbent.value, options.tolerance)) {
      converged = true;
      break;
    }
    if (evaluations >= options.max_boxes) break;
    parents.clear();
    while (!queue.empty() && parents.size() < kRound) {
      if (queue.top().upper > incumbent.value) parents.push_back(queue.top());
      queue.pop();
    }
    children.resize(2 * parents.size());
    pool.Run(parents.size(), [&](std::size_t i) {
      auto [l, r] = splitter.Split(parents[i].box);
      children[2 * i] = evaluate(l);
      children[2 * i + 1] = evaluate(r);
    });
    evaluations += children.size();
    for (const Child& c : children) incumbent.Offer(c.value, c.mid);
    for (Child& c : children)
      if (c.node.upper > incumbent.value) queue.push(std::move(c.node));
  }

  result.lower = incumbent.value;
  result.argmax = incumbent.point;
  result.upper = queue.empty() ? result.lower : std::max(result.lower, queue.top().upper);
  result.boxes = evaluations;
  result.converged = converged && Converged(result.upper, result.lower, options.tolerance);
  return result;
}

}  // namespace pneumo::synthesize::detail
