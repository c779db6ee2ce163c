// Link and sanity smoke tests of the optimisers the tuning layer uses: NLopt (local gradient-based,
// global derivative-free + polish) and Ipopt (interior point with exact first and second
// derivatives). Each solves a textbook problem with a known optimum.
#include <gtest/gtest.h>

#include <cmath>
#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>
#include <nlopt.hpp>
#include <vector>

namespace acsroute {
namespace {

// ------------------------------------------------------------------------------------------------
// NLopt: Rosenbrock f(x, y) = (1 - x)^2 + 100 (y - x^2)^2, minimum 0 at (1, 1).

struct RosenbrockCounter {
  int evaluations = 0;
};

double Rosenbrock(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  static_cast<RosenbrockCounter*>(data)->evaluations++;
  const double u = 1.0 - x[0], w = x[1] - x[0] * x[0];
  if (!grad.empty()) {
    grad[0] = -2.0 * u - 400.0 * x[0] * w;
    grad[1] = 200.0 * w;
  }
  return u * u + 100.0 * w * w;
}

// Tolerance of a converged local run. The Hessian at (1, 1) is [[802, -400], [-400, 200]] with
// eigenvalues 0.3994 and 1001.6 (condition ~2500). We stop on a relative step of 1e-10; in the
// soft direction of the valley the remaining error can be up to ~condition x step ~ 2500 * 1.4e-10
// = 3.5e-7, so we require 1e-6. (Rounding is far below: f and its gradient near (1, 1) are
// resolved to ~400 eps ~ 1e-13, i.e. x to ~1e-13 / 0.4.)
constexpr double kLocalTol = 1e-6;

nlopt::opt Lbfgs(RosenbrockCounter* counter) {
  nlopt::opt opt(nlopt::LD_LBFGS, 2);
  opt.set_min_objective(Rosenbrock, counter);
  opt.set_xtol_rel(1e-10);
  opt.set_maxeval(2000);
  return opt;
}

TEST(NloptSmoke, LbfgsWithAnalyticGradientMinimisesRosenbrock) {
  RosenbrockCounter counter;
  nlopt::opt opt = Lbfgs(&counter);
  std::vector<double> x = {-1.2, 1.0};  // the classic start, on the far side of the valley
  double f = 0.0;
  const nlopt::result res = opt.optimize(x, f);
  EXPECT_GT(res, 0) << "NLopt result " << res;  // positive codes are the success codes
  EXPECT_NE(res, nlopt::MAXEVAL_REACHED);
  EXPECT_NEAR(x[0], 1.0, kLocalTol);
  EXPECT_NEAR(x[1], 1.0, kLocalTol);
  // f - f* <= lambda_max / 2 * |dx|^2 ~ 500 * (1e-6)^2.
  EXPECT_LE(f, 500 * kLocalTol * kLocalTol);
  EXPECT_GT(counter.evaluations, 0);
}

TEST(NloptSmoke, GlobalDirectInBoxThenLocalPolishMinimisesRosenbrock) {
  RosenbrockCounter counter;
  nlopt::opt global(nlopt::GN_DIRECT_L, 2);
  global.set_min_objective(Rosenbrock, &counter);
  global.set_lower_bounds({-2.0, -2.0});
  global.set_upper_bounds({2.0, 2.0});
  global.set_maxeval(3000);
  std::vector<double> x = {0.0, 0.0};
  double f = 0.0;
  const nlopt::result res = global.optimize(x, f);
  EXPECT_GT(res, 0) << "NLopt result " << res;
  // The global stage need only land in the valley near the minimum: f < 1e-2. That implies
  // (1 - x)^2 < 1e-2 and 100 (y - x^2)^2 < 1e-2, i.e. |x - 1| < 0.1, |y - x^2| < 0.01 and so
  // |y - 1| < 0.1 * 2.1 + 0.01 = 0.22.
  ASSERT_LT(f, 1e-2);
  EXPECT_NEAR(x[0], 1.0, 0.1);
  EXPECT_NEAR(x[1], 1.0, 0.22);
  EXPECT_GE(x[0], -2.0);
  EXPECT_LE(x[1], 2.0);

  nlopt::opt local = Lbfgs(&counter);
  local.set_lower_bounds({-2.0, -2.0});
  local.set_upper_bounds({2.0, 2.0});
  const nlopt::result res2 = local.optimize(x, f);
  EXPECT_GT(res2, 0) << "NLopt result " << res2;
  EXPECT_NEAR(x[0], 1.0, kLocalTol);
  EXPECT_NEAR(x[1], 1.0, kLocalTol);
}

// ------------------------------------------------------------------------------------------------
// Ipopt: Hock-Schittkowski problem 71,
//   min  x1 x4 (x1 + x2 + x3) + x3
//   s.t. x1 x2 x3 x4 >= 25,  x1^2 + x2^2 + x3^2 + x4^2 = 40,  1 <= x <= 5,  start (1, 5, 5, 1).

using Ipopt::Index;
using Ipopt::Number;

class Hs071 final : public Ipopt::TNLP {
 public:
  std::vector<Number> x_opt, g_opt;
  Number f_opt = 0;
  Ipopt::SolverReturn status = Ipopt::INTERNAL_ERROR;
  bool finalized = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 4;
    m = 2;
    nnz_jac_g = 8;   // both constraints depend on all four variables
    nnz_h_lag = 10;  // dense lower triangle of a 4x4 matrix
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = 1.0;
      x_u[i] = 5.0;
    }
    if (m != 2) return false;
    g_l[0] = 25.0;
    g_u[0] = 2e19;  // Ipopt's default nlp_upper_bound_inf is 1e19: this means "no upper bound"
    g_l[1] = g_u[1] = 40.0;
    return true;
  }

  bool get_starting_point(Index, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;  // only a primal start is provided
    x[0] = 1.0;
    x[1] = 5.0;
    x[2] = 5.0;
    x[3] = 1.0;
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    const Number s = x[0] + x[1] + x[2];
    g[0] = x[3] * (s + x[0]);  // d/dx1 [x1 x4 s] = x4 s + x1 x4
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1.0;
    g[3] = x[0] * s;
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* row, Index* col,
                  Number* v) override {
    if (v == nullptr) {  // structure: row-major dense 2x4
      for (Index k = 0; k < 8; ++k) {
        row[k] = k / 4;
        col[k] = k % 4;
      }
      return true;
    }
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3];
    v[3] = x[0] * x[1] * x[2];
    for (Index j = 0; j < 4; ++j) v[4 + j] = 2.0 * x[j];
    return true;
  }

  // Hessian of the Lagrangian sigma f + l1 g1 + l2 g2, lower triangle in the order
  // (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
  bool eval_h(Index, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* v) override {
    if (v == nullptr) {
      Index k = 0;
      for (Index i = 0; i < 4; ++i) {
        for (Index j = 0; j <= i; ++j) {
          row[k] = i;
          col[k] = j;
          ++k;
        }
      }
      return true;
    }
    const Number l1 = lambda[0], l2 = lambda[1];
    // f: d2/dx1^2 = 2 x4, d2/dx1dx2 = d2/dx1dx3 = x4, d2/dx1dx4 = 2 x1 + x2 + x3,
    //    d2/dx2dx4 = d2/dx3dx4 = x1, all others 0.
    // g1 = x1 x2 x3 x4: d2/dxi dxj = product of the other two variables, diagonal 0.
    // g2: 2 I.
    v[0] = sigma * 2.0 * x[3] + l2 * 2.0;                          // (0,0)
    v[1] = sigma * x[3] + l1 * x[2] * x[3];                        // (1,0)
    v[2] = l2 * 2.0;                                               // (1,1)
    v[3] = sigma * x[3] + l1 * x[1] * x[3];                        // (2,0)
    v[4] = l1 * x[0] * x[3];                                       // (2,1)
    v[5] = l2 * 2.0;                                               // (2,2)
    v[6] = sigma * (2.0 * x[0] + x[1] + x[2]) + l1 * x[1] * x[2];  // (3,0)
    v[7] = sigma * x[0] + l1 * x[0] * x[2];                        // (3,1)
    v[8] = sigma * x[0] + l1 * x[0] * x[1];                        // (3,2)
    v[9] = l2 * 2.0;                                               // (3,3)
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn st, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number* g, const Number*, Number f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    status = st;
    x_opt.assign(x, x + n);
    g_opt.assign(g, g + m);
    f_opt = f;
    finalized = true;
  }
};

TEST(IpoptSmoke, Hs071WithExactDerivativesReachesKnownOptimum) {
  Ipopt::SmartPtr<Hs071> problem = new Hs071();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  // KKT error 1e-10 (instead of the default 1e-8) so that the solver's error is well below the
  // reference's last digit; bounds not relaxed, so the active bound x1 >= 1 is met to O(mu/z1)
  // ~ 1e-11 rather than to the default relaxation 1e-8.
  app->Options()->SetNumericValue("tol", 1e-10);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  ASSERT_EQ(app->Initialize(std::string("")), Ipopt::Solve_Succeeded);  // "": no options file
  const Ipopt::ApplicationReturnStatus st =
      app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(problem));
  ASSERT_EQ(st, Ipopt::Solve_Succeeded);
  ASSERT_TRUE(problem->finalized);
  EXPECT_EQ(problem->status, Ipopt::SUCCESS);
  const std::vector<Number>& x = problem->x_opt;
  ASSERT_EQ(x.size(), 4u);

  // HS071 satisfies LICQ, strict complementarity and second-order sufficiency at x*, so the
  // distance to x* is of the order of the final KKT error (1e-10) times a modest condition
  // number: <= 1e-9.
  constexpr double kSolver = 1e-9;
  // (a) The published optimum (Hock & Schittkowski; Ipopt's documentation) is quoted with its
  // digits truncated, not rounded (x2 = 4.7429996372... appears as 4.74299963): it is within one
  // unit of the last digit, 1e-8 for x and 1e-7 for f. f* also moves by |grad f| |dx| <= 30
  // kSolver.
  const double x_pub[4] = {1.00000000, 4.74299963, 3.82114998, 1.37940829};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], x_pub[i], 1e-8 + kSolver) << i;
  EXPECT_NEAR(problem->f_opt, 17.0140173, 1e-7 + 30 * kSolver);
  // (b) The optimum to 16 digits, from solving the KKT conditions (x1 = 1 active, both
  // constraints active) by Newton's method in 30-digit arithmetic (mpmath): the solver's error
  // alone.
  const double x_kkt[4] = {1.0, 4.742999637264417, 3.821149984184874, 1.379408293172672};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[i], x_kkt[i], kSolver) << i;
  EXPECT_NEAR(problem->f_opt, 17.01401728915630, 30 * kSolver);
  // Constraints: g1 active at 25 and g2 = 40, to the solver's tolerance (|grad g| <= 2 |x| ~ 14).
  EXPECT_NEAR(problem->g_opt[0], 25.0, 100 * kSolver);
  EXPECT_NEAR(problem->g_opt[1], 40.0, 100 * kSolver);
  for (double xi : x) {
    EXPECT_GE(xi, 1.0);
    EXPECT_LE(xi, 5.0);
  }
}

}  // namespace
}  // namespace acsroute
