// The Ipopt backend: the C++ TNLP API, dense Jacobian, limited-memory Hessian.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <algorithm>

#include "nlp.hpp"

namespace pneumo::synthesize::detail {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class Adapter final : public Ipopt::TNLP {
 public:
  explicit Adapter(const Nlp& p) : p_(p), jac_(static_cast<std::size_t>(p.m * p.n)) {}
  NlpResult result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_.n;
    m = p_.m;
    nnz_jac_g = p_.n * p_.m;
    nnz_h_lag = 0;
    index_style = TNLP::C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) x_l[i] = p_.lo[i], x_u[i] = p_.hi[i];
    for (Index j = 0; j < m; ++j) g_l[j] = -2e19, g_u[j] = 0.0;
    return true;
  }
  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    std::copy(p_.x0.begin(), p_.x0.begin() + n, x);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.f(x, nullptr);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    p_.f(x, grad);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    p_.g(x, g, nullptr);
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index j = 0; j < m; ++j)
        for (Index i = 0; i < n; ++i) rows[j * n + i] = j, cols[j * n + i] = i;
      return true;
    }
    std::vector<double> g(static_cast<std::size_t>(m));
    p_.g(x, g.data(), values);
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result.x.assign(x, x + n);
    result.f = obj_value;
    result.success = status == Ipopt::SUCCESS || status == Ipopt::STOP_AT_ACCEPTABLE_POINT;
    result.status = "ipopt: status " + std::to_string(static_cast<int>(status));
  }

 private:
  const Nlp& p_;
  std::vector<double> jac_;
};

}  // namespace

NlpResult SolveWithIpopt(const Nlp& problem) {
  Ipopt::SmartPtr<Adapter> nlp = new Adapter(problem);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetIntegerValue("max_iter", 3000);
  NlpResult r;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    r.status = "ipopt: initialization failed";
    r.x = problem.x0;
    return r;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  r = nlp->result;
  if (r.x.empty()) r.x = problem.x0;
  r.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  r.status += " (application status " + std::to_string(static_cast<int>(status)) + ")";
  return r;
}

}  // namespace pneumo::synthesize::detail
