#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <queue>
#include <thread>
#include <utility>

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

// Shared by the threads: the best value found and where.
class Incumbent {
 public:
  explicit Incumbent(const MaximizeResult& start) : value_(start.lower), point_(start.argmax) {}
  double value() const { return value_.load(std::memory_order_relaxed); }
  void Offer(double v, const Vars<double>& x) {
    if (!(v > value())) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (v > value_.load()) {
      value_.store(v);
      point_ = x;
    }
  }
  Vars<double> point() {
    std::lock_guard<std::mutex> lock(mutex_);
    return point_;
  }

 private:
  std::atomic<double> value_;
  std::mutex mutex_;
  Vars<double> point_;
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

MaximizeResult Maximize(const MaximizeProblem& problem, const std::vector<PointBox>& boxes,
                        const MaximizeOptions& options, const MaximizeResult& start) {
  MaximizeResult result;
  if (boxes.empty()) return result;
  const Splitter splitter(boxes, problem.value);
  Incumbent incumbent(start);
  std::atomic<std::size_t> evaluations{0};
  auto evaluate = [&](const PointBox& box) {
    evaluations.fetch_add(1, std::memory_order_relaxed);
    const Vars<double> mid = Midpoint(box);
    incumbent.Offer(problem.value(mid), mid);
    return Node{problem.upper(ToIntervals(box)), box};
  };

  // Enough starting boxes that both threads have work: split the worst ones.
  std::priority_queue<Node> initial;
  for (const auto& b : boxes) initial.push(evaluate(b));
  const int threads = std::max(1, options.threads);
  while (initial.size() < static_cast<std::size_t>(8 * threads)) {
    Node top = initial.top();
    initial.pop();
    auto [l, r] = splitter.Split(top.box);
    initial.push(evaluate(l));
    initial.push(evaluate(r));
  }
  std::vector<std::vector<Node>> shares(threads);
  for (int i = 0; !initial.empty(); ++i, initial.pop()) shares[i % threads].push_back(initial.top());

  std::vector<double> remaining_upper(threads, -std::numeric_limits<double>::infinity());
  std::vector<char> thread_converged(threads, 0);
  auto work = [&](int id) {
    std::priority_queue<Node> queue(shares[id].begin(), shares[id].end());
    bool done = false;
    while (!queue.empty()) {
      const double best = incumbent.value();
      if (queue.top().upper <= best) {  // cannot beat the best value: nothing left to prove here
        queue.pop();
        continue;
      }
      if (Converged(queue.top().upper, best, options.tolerance)) {
        done = true;
        break;
      }
      if (evaluations.load(std::memory_order_relaxed) >= options.max_boxes) break;
      const Node node = queue.top();
      queue.pop();
      auto [l, r] = splitter.Split(node.box);
      for (const PointBox* child : {&l, &r}) {
        Node n = evaluate(*child);
        if (n.upper > incumbent.value()) queue.push(std::move(n));
      }
    }
    if (queue.empty()) done = true;
    remaining_upper[id] = queue.empty() ? -std::numeric_limits<double>::infinity()
                                        : queue.top().upper;
    thread_converged[id] = done;
  };
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& t : pool) t.join();

  result.lower = incumbent.value();
  result.argmax = incumbent.point();
  result.upper = std::max(result.lower,
                          *std::max_element(remaining_upper.begin(), remaining_upper.end()));
  result.boxes = evaluations.load();
  result.converged = std::all_of(thread_converged.begin(), thread_converged.end(),
                                 [](char c) { return c != 0; }) &&
                     Converged(result.upper, result.lower, options.tolerance);
  return result;
}

}  // namespace pneumo::synthesize::detail
