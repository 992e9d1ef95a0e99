// PTEM: the solved sigma puts one obstacle's boundary at rho (found here by
// bisection on the field itself), the gradient matches central differences,
// two obstacles merge where the closed form says, and a rho beyond
// 1/sqrt(pi e f_r) is refused.
#include <cmath>
#include <string_view>

#include "machines/ptem/ptem.hpp"
#include "tests/portable/ugv_test.hpp"
#include "msg/units.hpp"

using namespace ugv;

namespace {
constexpr double kE = 2.71828182845904523536;

// Distance from mu along direction (c, s) where the field crosses f_r, by
// bisection between a restricted and a free point (the field falls outwards).
double boundary_along(const ptem::Ptem& m, double mx, double my, double c, double s, double lo,
                      double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (m.value(Eigen::Vector2d(mx + mid * c, my + mid * s)) >= m.restricted_level()) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}
}  // namespace

UGV_TEST(Ptem, MaxBoundaryRadiusIsOneOverSqrtPiEFr) {
  // By hand: f_r = 1/(pi e) gives exactly 1 m; f_r = 4/(pi e) gives 0.5 m.
  UGV_EXPECT_NEAR(ptem::max_boundary_radius_m(1.0 / (msg::kPi * kE)), 1.0, 1e-12);
  UGV_EXPECT_NEAR(ptem::max_boundary_radius_m(4.0 / (msg::kPi * kE)), 0.5, 1e-12);
}

UGV_TEST(Ptem, OneObstacleBoundaryIsRho) {
  const double levels[] = {0.01, 0.05, 0.2, 1.0, 5.0};
  for (double f_r : levels) {
    const double rho_max = ptem::max_boundary_radius_m(f_r);
    const double radii[] = {0.01, 0.05, 0.127 + 0.35, 0.3 * rho_max, 0.9 * rho_max,
                            0.999 * rho_max, 0.999999 * rho_max};
    for (double rho : radii) {
      if (rho >= rho_max) continue;
      double s = 0.0;
      UGV_ASSERT_TRUE(ptem::solve_sigma2(rho, f_r, s) == ptem::SolveStatus::Ok);
      // The smaller root: peak at least e times f_r (u = 2 pi s f_r <= 1/e).
      UGV_EXPECT_TRUE(2.0 * msg::kPi * s * f_r <= 1.0 / kE * (1.0 + 1e-12));
      // The equation itself, rho^2 = 2 s ln(1/(2 pi s f_r)).
      UGV_EXPECT_NEAR(2.0 * s * std::log(1.0 / (2.0 * msg::kPi * s * f_r)), rho * rho,
                      1e-12 * rho * rho);
      UGV_EXPECT_NEAR(ptem::boundary_radius_m(s, f_r), rho, 1e-9 * rho);
      // The field's own boundary, in three directions, around an obstacle away
      // from the origin.
      ptem::Ptem m(f_r);
      UGV_ASSERT_TRUE(m.add(Eigen::Vector2d(3.0, -2.0), rho) == ptem::AddStatus::Ok);
      const double dirs[] = {0.0, 2.1, -1.3};
      for (double d : dirs) {
        const double b = boundary_along(m, 3.0, -2.0, std::cos(d), std::sin(d), 0.0, 2.0 * rho_max);
        UGV_EXPECT_NEAR(b, rho, 1e-9 * rho);
      }
      // Peak at the centre: 1/(2 pi s).
      UGV_EXPECT_NEAR(m.value(Eigen::Vector2d(3.0, -2.0)), 1.0 / (2.0 * msg::kPi * s),
                      1e-12 / (2.0 * msg::kPi * s));
    }
  }
}

UGV_TEST(Ptem, KnownSigmaForAHandPickedCase) {
  // Pick u = 2 pi s f_r = e^-3 (smaller branch, L = -3): k = -u ln u = 3 e^-3,
  // rho^2 = k / (pi f_r). With f_r = 0.1: s = e^-3 / (0.2 pi).
  const double f_r = 0.1;
  const double rho = std::sqrt(3.0 * std::exp(-3.0) / (msg::kPi * f_r));
  double s = 0.0;
  UGV_ASSERT_TRUE(ptem::solve_sigma2(rho, f_r, s) == ptem::SolveStatus::Ok);
  UGV_EXPECT_NEAR(s, std::exp(-3.0) / (0.2 * msg::kPi), 1e-12);
}

UGV_TEST(Ptem, GradientMatchesCentralDifferences) {
  ptem::Ptem m(0.05);
  UGV_ASSERT_TRUE(m.add(Eigen::Vector2d(1.0, 1.0), 0.5) == ptem::AddStatus::Ok);
  UGV_ASSERT_TRUE(m.add(Eigen::Vector2d(1.8, 0.7), 0.6) == ptem::AddStatus::Ok);
  UGV_ASSERT_TRUE(m.add(Eigen::Vector2d(-0.5, 2.0), 0.3) == ptem::AddStatus::Ok);
  const double h = 1e-6;
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector2d p(-1.0 + 0.09 * i, 2.5 - 0.07 * i);
    Eigen::Vector2d g;
    const double f = m.value_and_gradient(p, g);
    UGV_EXPECT_NEAR(f, m.value(p), 1e-15);
    const double fx = (m.value(p + Eigen::Vector2d(h, 0)) - m.value(p - Eigen::Vector2d(h, 0))) / (2 * h);
    const double fy = (m.value(p + Eigen::Vector2d(0, h)) - m.value(p - Eigen::Vector2d(0, h))) / (2 * h);
    const double scale = 1e-6 * (std::fabs(fx) + std::fabs(fy)) + 1e-8;
    UGV_EXPECT_NEAR(g.x(), fx, scale);
    UGV_EXPECT_NEAR(g.y(), fy, scale);
    const Eigen::Vector2d g2 = m.gradient(p);
    UGV_EXPECT_NEAR(g2.x(), g.x(), 0.0);
    UGV_EXPECT_NEAR(g2.y(), g.y(), 0.0);
  }
  // The gradient points up the hill: towards an obstacle, from outside it.
  const Eigen::Vector2d g = m.gradient(Eigen::Vector2d(-0.5, 2.5));
  UGV_EXPECT_TRUE(g.y() < 0.0);
}

UGV_TEST(Ptem, TwoObstaclesMergeWhereTheSumSays) {
  const double f_r = 0.05;
  const double rho = 0.5;
  double s = 0.0;
  UGV_ASSERT_TRUE(ptem::solve_sigma2(rho, f_r, s) == ptem::SolveStatus::Ok);
  const double peak = 1.0 / (2.0 * msg::kPi * s);
  // Two equal Gaussians at (+-a, 0): the midpoint is restricted when
  // 2 peak exp(-a^2/(2 s)) >= f_r, i.e. a^2 <= rho^2 + 2 s ln 2.
  const double a_merge = std::sqrt(rho * rho + 2.0 * s * std::log(2.0));
  const double a = 0.5 * (rho + a_merge);  // outside each single boundary
  UGV_ASSERT_TRUE(a > rho);
  ptem::Ptem one(f_r);
  one.add(Eigen::Vector2d(a, 0.0), rho);
  ptem::Ptem two(f_r);
  two.add(Eigen::Vector2d(a, 0.0), rho);
  two.add(Eigen::Vector2d(-a, 0.0), rho);
  const Eigen::Vector2d mid(0.0, 0.0);
  UGV_EXPECT_FALSE(one.restricted(mid));  // a single obstacle leaves it free
  UGV_EXPECT_TRUE(two.restricted(mid));   // the pair closes the gap
  UGV_EXPECT_NEAR(two.value(mid), 2.0 * peak * std::exp(-a * a / (2.0 * s)), 1e-12 * peak);
  // The waist: on the bisector the boundary is where 2 peak exp(-(a^2+y^2)/(2s))
  // = f_r, i.e. y_w^2 = rho^2 + 2 s ln 2 - a^2.
  const double y_w = std::sqrt(a_merge * a_merge - a * a);
  UGV_EXPECT_NEAR(two.value(Eigen::Vector2d(0.0, y_w)), f_r, 1e-9 * f_r);
  UGV_EXPECT_NEAR(boundary_along(two, 0.0, 0.0, 0.0, 1.0, 0.0, 2.0), y_w, 1e-9 * y_w);
  // On the axis the outer boundary is the root of
  // peak (exp(-(x-a)^2/2s) + exp(-(x+a)^2/2s)) = f_r, at or beyond a + rho (the
  // neighbour's tail 2a + rho away is e^-51 of its peak here: no visible shift).
  UGV_EXPECT_TRUE(two.restricted(Eigen::Vector2d(a + rho, 0.0)));
  double lo = a + rho;
  double hi = a + 2.0 * rho;
  for (int i = 0; i < 200; ++i) {
    const double x = 0.5 * (lo + hi);
    const double sum = peak * (std::exp(-(x - a) * (x - a) / (2 * s)) +
                               std::exp(-(x + a) * (x + a) / (2 * s)));
    (sum >= f_r ? lo : hi) = x;
  }
  const double x_b = 0.5 * (lo + hi);
  UGV_EXPECT_NEAR(boundary_along(two, 0.0, 0.0, 1.0, 0.0, a, a + 2.0 * rho), x_b, 1e-9);
  UGV_EXPECT_TRUE(x_b >= a + rho);
  // Further apart than a_merge, the gap between them is free again.
  ptem::Ptem apart(f_r);
  apart.add(Eigen::Vector2d(1.01 * a_merge, 0.0), rho);
  apart.add(Eigen::Vector2d(-1.01 * a_merge, 0.0), rho);
  UGV_EXPECT_FALSE(apart.restricted(mid));
}

UGV_TEST(Ptem, RefusesRhoWithoutSolution) {
  const double f_r = 0.05;
  const double rho_max = ptem::max_boundary_radius_m(f_r);  // 1.530 m
  UGV_EXPECT_NEAR(rho_max, 1.0 / std::sqrt(msg::kPi * kE * 0.05), 1e-12);
  double s = -1.0;
  UGV_EXPECT_TRUE(ptem::solve_sigma2(rho_max * (1.0 + 1e-6), f_r, s) ==
                  ptem::SolveStatus::NoSolution);
  UGV_EXPECT_TRUE(ptem::solve_sigma2(2.0 * rho_max, f_r, s) == ptem::SolveStatus::NoSolution);
  UGV_EXPECT_NEAR(s, -1.0, 0.0);  // untouched
  UGV_EXPECT_TRUE(ptem::solve_sigma2(0.0, f_r, s) == ptem::SolveStatus::BadInput);
  UGV_EXPECT_TRUE(ptem::solve_sigma2(0.5, 0.0, s) == ptem::SolveStatus::BadInput);
  UGV_EXPECT_TRUE(ptem::solve_sigma2(NAN, f_r, s) == ptem::SolveStatus::BadInput);
  ptem::Ptem m(f_r);
  UGV_EXPECT_TRUE(m.add(Eigen::Vector2d(0, 0), 1.1 * rho_max) == ptem::AddStatus::NoSolution);
  UGV_EXPECT_TRUE(m.add(Eigen::Vector2d(NAN, 0), 0.5) == ptem::AddStatus::BadInput);
  UGV_EXPECT_EQ(m.size(), 0u);
  UGV_EXPECT_NEAR(m.value(Eigen::Vector2d(0, 0)), 0.0, 0.0);
  // Just inside the limit: the double root, s = 1/(2 pi e f_r).
  UGV_ASSERT_TRUE(ptem::solve_sigma2(rho_max * (1.0 - 1e-12), f_r, s) == ptem::SolveStatus::Ok);
  UGV_EXPECT_NEAR(s, 1.0 / (2.0 * msg::kPi * kE * f_r), 1e-4 / (2.0 * msg::kPi * kE * f_r));
  UGV_EXPECT_EQ(std::string_view(ptem::solve_status_name(ptem::SolveStatus::NoSolution)) ==
                    std::string_view("no_solution"),
                true);
}

UGV_TEST(Ptem, BoundedTable) {
  ptem::Ptem m(0.05);
  for (int i = 0; i < ptem::Ptem::kCapacity; ++i) {
    UGV_EXPECT_TRUE(m.add(Eigen::Vector2d(i, 0), 0.4) == ptem::AddStatus::Ok);
  }
  UGV_EXPECT_TRUE(m.add(Eigen::Vector2d(0, 5), 0.4) == ptem::AddStatus::Full);
  UGV_EXPECT_EQ(m.size(), ptem::Ptem::kCapacity);
  m.clear();
  UGV_EXPECT_EQ(m.size(), 0u);
}
