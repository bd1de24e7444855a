// The CoM optimization's algebra against independent computations: finite differences,
// quadrature, and the textbook ZMP of a point mass on flat ground.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "core/planning/com_spline.hpp"

namespace pronk::planning {
namespace {

const Eigen::Vector3d kG(0, 0, -9.81);

TEST(ComSpline, BasisDerivativesMatchFiniteDifferences) {
  const double h = 1e-6;
  for (double t : {0.0, 0.07, 0.3, 1.2}) {
    EXPECT_LT((etaDot(t) - (eta(t + h) - eta(t - h)) / (2 * h)).norm(), 1e-7) << t;
    EXPECT_LT((etaDdot(t) - (etaDot(t + h) - etaDot(t - h)) / (2 * h)).norm(), 1e-6) << t;
  }
  // The design's η̈ = [20t³ 12t² 6t 2 0 0] (the notes print 6tᵗ).
  EXPECT_DOUBLE_EQ(etaDdot(0.5)[2], 3.0);
}

// ∫ ẍ² dt by 2000-interval Simpson quadrature against αᵀ Q α, for random coefficients.
TEST(ComSpline, AccelerationCostIsTheIntegralOfSquaredAcceleration) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (double dt : {0.05, 0.2, 0.6, 1.5}) {
    const Matrix6d Q = accelerationCost(dt);
    EXPECT_LT((Q - Q.transpose()).norm(), 1e-12);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Matrix6d>(Q).eigenvalues().minCoeff(), -1e-9);
    for (int k = 0; k < 5; ++k) {
      Vector6d alpha;
      for (int i = 0; i < 6; ++i) alpha[i] = n(rng);
      const int N = 2000;
      double integral = 0.0;
      for (int i = 0; i <= N; ++i) {
        const double t = dt * i / N, w = (i == 0 || i == N) ? 1 : (i % 2 ? 4 : 2);
        const double acc = etaDdot(t).dot(alpha);
        integral += w * acc * acc;
      }
      integral *= dt / (3.0 * N);
      EXPECT_NEAR(alpha.dot(Q * alpha), integral, 1e-9 * (1.0 + integral)) << dt;
    }
  }
}

TEST(Zmp, MatchesTheTextbookFormOnFlatGround) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), 0.3 + 0.3 * u(rng) + 0.3);
    const Eigen::Vector3d a(3 * u(rng), 3 * u(rng), 4 * u(rng));
    const Eigen::Vector3d z = zmp(p, a, Eigen::Vector3d::UnitZ(), kG);
    EXPECT_NEAR(z.x(), p.x() - p.z() * a.x() / (9.81 + a.z()), 1e-12);
    EXPECT_NEAR(z.y(), p.y() - p.z() * a.y() / (9.81 + a.z()), 1e-12);
    EXPECT_NEAR(z.z(), 0.0, 1e-12);
  }
}

// The flipped inequality: whenever the robot is supported (nᵀ(g − p̈) < 0), c ≤ 0 exactly when
// the ZMP is on the inner side of the edge — on flat and on tilted ground.
TEST(Zmp, ConstraintSignAgreesWithTheZmpSideOfTheEdge) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, outside = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d n =
        k % 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 1).normalized();
    // An edge in the ground plane: inward normal d ⟂ n, offset r.
    Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng));
    d = (d - d.dot(n) * n).normalized();
    const double r = 0.2 * u(rng);
    const Eigen::Vector3d p = 0.5 * Eigen::Vector3d(u(rng), u(rng), 0) + (0.45 + 0.1 * u(rng)) * n;
    const Eigen::Vector3d pdd(4 * u(rng), 4 * u(rng), 5 * u(rng));
    ASSERT_LT(n.dot(kG - pdd), 0.0);
    const Eigen::Vector3d z = zmp(p, pdd, n, kG);
    EXPECT_NEAR(n.dot(z), 0.0, 1e-12) << "the ZMP lies on the ground plane";
    const double side = d.dot(z) + r;
    const double c = zmpConstraint(p, pdd, d, r, n, kG);
    if (std::abs(side) < 1e-9) continue;
    EXPECT_EQ(c <= 0.0, side >= 0.0) << "state " << k;
    (side >= 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(outside, 300);
}

TEST(Zmp, GradientsMatchFiniteDifferences) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d n = Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 1).normalized();
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), 0).normalized();
    const double r = u(rng);
    const Eigen::Vector3d p(u(rng), u(rng), 0.5 + 0.1 * u(rng)), pdd(3 * u(rng), 3 * u(rng), 3 * u(rng));
    Eigen::Vector3d gp, gpdd;
    zmpConstraintGradient(p, pdd, d, r, n, kG, gp, gpdd);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e = Eigen::Vector3d::Unit(i) * h;
      const double fp = (zmpConstraint(p + e, pdd, d, r, n, kG) - zmpConstraint(p - e, pdd, d, r, n, kG)) / (2 * h);
      const double fa = (zmpConstraint(p, pdd + e, d, r, n, kG) - zmpConstraint(p, pdd - e, d, r, n, kG)) / (2 * h);
      EXPECT_NEAR(gp[i], fp, 1e-7);
      EXPECT_NEAR(gpdd[i], fa, 1e-7);
    }
  }
}

}  // namespace
}  // namespace pronk::planning
