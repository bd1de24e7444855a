// The algebra of the CoM motion optimization (docs/method.md §3): quintic segments, their
// closed-form acceleration cost, and the ZMP edge constraint with its gradients.
//
// Per axis a segment is x(t) = η(t)ᵀ α on t ∈ [0, Δt], η = [t⁵ t⁴ t³ t² t 1]ᵀ.
// ZMP (flat or tilted ground through the origin with normal n, gravity g): with the
// gravito-inertial acceleration a = g − p̈ (per unit mass, L̇ ≈ 0),
//   p_ZMP = n × (p × a) / (nᵀ a).
// An edge dᵀ p_ZMP + r ≥ 0 multiplied by nᵀa — negative whenever the robot is supported —
// flips: c(p, p̈) = dᵀ S(n) S(p) a + r nᵀ a ≤ 0, with ∇_p c = Γ(p̈ − g), ∇_p̈ c = −Γ p − r n,
// Γ = S(S(n)ᵀ d).
#pragma once

#include <Eigen/Core>

namespace pronk::planning {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

Vector6d eta(double t);
Vector6d etaDot(double t);
Vector6d etaDdot(double t);

// Q = ∫₀^Δt η̈ η̈ᵀ dt, so that ∫ ẍ² dt = αᵀ Q α for one axis.
Matrix6d accelerationCost(double dt);

Eigen::Vector3d zmp(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& n,
                    const Eigen::Vector3d& g);

// The edge constraint c ≤ 0 (d: the edge's inward normal, as a 3-vector in the ground plane).
double zmpConstraint(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& d, double r,
                     const Eigen::Vector3d& n, const Eigen::Vector3d& g);
void zmpConstraintGradient(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& d, double r,
                           const Eigen::Vector3d& n, const Eigen::Vector3d& g, Eigen::Vector3d& grad_p,
                           Eigen::Vector3d& grad_p_ddot);

}  // namespace pronk::planning
