// The NLopt backend: LD_SLSQP with analytic gradients.
#include <nlopt.hpp>

#include "nlp.hpp"

namespace pneumo::synthesize::detail {
namespace {

struct Data {
  const Nlp* problem;
  int evaluations{};
};

double Objective(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<Data*>(data);
  ++d->evaluations;
  (void)n;
  return d->problem->f(x, grad);
}

void Constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                 void* data) {
  (void)m;
  (void)n;
  static_cast<Data*>(data)->problem->g(x, result, grad);  // NLopt's layout is m x n row-major
}

}  // namespace

NlpResult SolveWithNlopt(const Nlp& problem) {
  const unsigned n = static_cast<unsigned>(problem.n);
  nlopt::opt opt(nlopt::LD_SLSQP, n);
  Data data{&problem};
  opt.set_lower_bounds(problem.lo);
  opt.set_upper_bounds(problem.hi);
  opt.set_min_objective(Objective, &data);
  opt.add_inequality_mconstraint(Constraints, &data,
                                 std::vector<double>(static_cast<std::size_t>(problem.m), 1e-9));
  opt.set_xtol_rel(1e-10);
  opt.set_ftol_rel(1e-12);
  opt.set_maxeval(2000);
  NlpResult r;
  r.x = problem.x0;
  try {
    const nlopt::result code = opt.optimize(r.x, r.f);
    r.success = code > 0;
    r.status = "nlopt LD_SLSQP: " + std::string(nlopt_result_to_string(static_cast<nlopt_result>(code)));
  } catch (const std::exception& e) {
    r.success = false;
    r.status = std::string("nlopt LD_SLSQP: ") + e.what();
    r.f = problem.f(r.x.data(), nullptr);
  }
  r.iterations = data.evaluations;
  return r;
}

NlpResult Solve(const Nlp& problem, Solver backend) {
  return backend == Solver::kIpopt ? SolveWithIpopt(problem) : SolveWithNlopt(problem);
}

}  // namespace pneumo::synthesize::detail
