// Private: one small smooth NLP interface with two backends (NLopt LD_SLSQP, Ipopt).
//   minimize f(x) subject to g_i(x) <= 0, lo <= x <= hi.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "pneumo/synthesize/synthesize.hpp"

namespace pneumo::synthesize::detail {

struct Nlp {
  int n{}, m{};
  std::vector<double> x0, lo, hi;
  // f(x), and its gradient into `grad` (size n) when not null.
  std::function<double(const double* x, double* grad)> f;
  // g(x) into `g` (size m), and the dense Jacobian into `jac` (m x n, row-major) when not null.
  std::function<void(const double* x, double* g, double* jac)> g;
};

struct NlpResult {
  bool success{};
  std::vector<double> x;
  double f{};
  int iterations{};
  std::string status;
};

NlpResult Solve(const Nlp& problem, Solver backend);
NlpResult SolveWithNlopt(const Nlp& problem);
NlpResult SolveWithIpopt(const Nlp& problem);

}  // namespace pneumo::synthesize::detail
