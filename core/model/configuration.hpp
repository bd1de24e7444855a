// Operations on q, a point of SE(3) × R^nj (docs/conventions.md): it is no vector space, so it is moved
// along u with the exponential map, never by adding.
#pragma once

#include <Eigen/Core>
#include <string>

#include "core/model/model.hpp"

namespace pronk::model {

// q_next = q ⊕ u·dt: p_WB += v_B dt (world), q_WB ← q_WB ⊗ exp(ω_WB dt / 2) (body), q_j += q̇_j dt.
void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& u, double dt, Eigen::Ref<Eigen::VectorXd> q_next);

// Empty if q is a valid configuration (right size, finite, unit quaternion within tol),
// else what is wrong with it.
std::string checkConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                               double quaternion_tol = 1e-6);

}  // namespace pronk::model
