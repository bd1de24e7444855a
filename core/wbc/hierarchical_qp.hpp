// Hierarchical optimization with strict priorities (docs/method.md §6; Bellicoso et al.). A level is
// a task (A, b, D, f): A x = b in the least-squares sense and D x ≤ f. Level k is solved in the
// null space of every equality above it and subject to every inequality above it (their slacks
// frozen); its own inequalities get slacks only if they cannot be met. Each level is one convex
// QP on eiquadprog, in the coordinates of the null space that remains: with 4 stance feet the
// whole-body controller's levels shrink from 30 variables to 24, 12 and 6.
//
// Every buffer is sized at construction for the shape given (variables, rows per level), so a
// solve allocates nothing: the null-space basis is an n × n matrix whose first nz columns are
// orthonormal (until a level with inequalities needs it, kept as the reflectors that made it), and
// each level holds a QP of every size its null space can have, so no rank reaches the heap.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace eiquadprog::solvers {
class EiquadprogFast;
}

namespace pronk::wbc {

struct LevelShape {
  int equalities = 0;
  int inequalities = 0;
};

struct Level {
  Eigen::MatrixXd A;  // equalities × n
  Eigen::VectorXd b;
  Eigen::MatrixXd D;  // inequalities × n
  Eigen::VectorXd f;
};

enum class QpStatus { kOk, kSlackUsed, kFailed };

class HierarchicalQp {
 public:
  HierarchicalQp(int n, const std::vector<LevelShape>& levels);
  ~HierarchicalQp();
  HierarchicalQp(const HierarchicalQp&) = delete;
  HierarchicalQp& operator=(const HierarchicalQp&) = delete;

  int variables() const { return n_; }
  std::vector<Level>& levels() { return levels_; }
  const std::vector<Level>& levels() const { return levels_; }

  // Solves levels 0..count−1 (all by default). kFailed: some level's QP failed; that level then
  // changed nothing (the levels above keep what they achieved) and the levels below still ran.
  QpStatus solve(int count = -1);
  // Level QPs that failed since construction (each is also in levelStatus()).
  std::uint64_t failures() const { return failures_; }
  const Eigen::VectorXd& x() const { return x_; }
  // Slacks of level k's inequalities (zero where they hold), and each level's QP status.
  const Eigen::VectorXd& slack(int k) const { return slack_[k]; }
  QpStatus levelStatus(int k) const { return status_[k]; }

  // Regularization of the null-space coordinates: keeps every QP strictly convex; the solution
  // is the one of least norm among the optimal ones, to this weight.
  double regularization = 1e-9;
  // Directions below this (relative to the largest row of a level) count as zero for the null space.
  double rank_tolerance = 1e-9;
  // Inequalities of levels above hold to this much, so that roundoff in x never makes a lower
  // level's QP look infeasible; to 100 times this after a retry at a degenerate vertex.
  double feasibility_tolerance = 1e-9;

 private:
  struct SizedQp;
  struct Work;
  // One level's Householder reflectors, acting on coordinates offset.. of x.
  struct Reflectors {
    const Work* w;
    int rank;
    int offset;
  };
  bool solveLevel(int k, bool last);
  void projectEqualities(Work& w, const Level& L);
  void shrinkNullSpace(Work& w, bool solve);
  void formZ();
  template <typename Derived>
  void applyOnTheLeft(const Reflectors& h, Eigen::MatrixBase<Derived>& X);

  int n_;
  std::vector<Level> levels_;
  std::vector<std::unique_ptr<Work>> levels_work_;
  std::vector<Eigen::VectorXd> slack_;
  std::vector<QpStatus> status_;
  std::uint64_t failures_ = 0;
  int nz_;  // columns of Z spanning the null space so far
  Eigen::VectorXd x_;
  Eigen::MatrixXd Z_;  // formed only once a level with inequalities needs it
  bool z_formed_ = false;
  std::vector<Reflectors> reflectors_;  // until then, Z = H₁ H₂ ⋯ [0; I] from these
  Eigen::MatrixXd AH_;                  // A H₁ H₂ ⋯
  Eigen::MatrixXd DZ_;  // D Z of the inequalities of the levels solved so far (dz_rows_ of them)
  int dz_rows_ = 0;
  Eigen::VectorXd Dx_;  // D x of the same rows
  Eigen::MatrixXd Z_next_, DZ_next_;  // Z Q and D Z Q as they are formed, then swapped in
  Eigen::MatrixXd Zt_;                // Zᵀ of the formed Z, for the products with sparse rows
  Eigen::MatrixXd Q_;                 // a level's Q[:, r:]
  Eigen::VectorXd w_;                 // Q [y; 0], and a row of a product with sparse rows
  Eigen::VectorXd work_;              // reflectRight's workspace
};

}  // namespace pronk::wbc
