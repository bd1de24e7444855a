// A convex QP over a chain (docs/method.md §3, "Cost linear in the horizon"): variables
// x = [x_0; …; x_K; b], blocks x_k of a few variables each and a border b of a few more. The cost
// ½xᵀPx + qᵀx couples only neighbouring blocks (a link k is the pair x_k, x_{k+1}) and is
// diagonal in b; each inequality row touches one link and at most one border variable:
//   aᵀ [x_k; x_{k+1}] + c b_i ≤ d.
// The CoM problem in knot states is such a QP: a segment is a link, the slacks are the border.
//
// Solved by a primal–dual interior-point method (Mehrotra's predictor–corrector). Its Newton
// matrix P + Cᵀ W C keeps the chain's shape — block tridiagonal with a border — so it is factored
// by a block Cholesky recursion along the chain and a Schur complement for the border, and one
// iteration costs O(K): the CoM plan's cost grows linearly with its horizon, where an active-set
// method on the dense problem grows with its cube.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <span>
#include <vector>

namespace pronk::planning {

class ChainQp {
 public:
  struct Options {
    int max_iterations = 80;
    double tolerance = 1e-9;  // the primal residual (relative) and the duality gap sᵀz (relative to the cost)
    // The dual residual, relative to its terms: with the rows' weights z/s growing without bound
    // as μ → 0, the Newton matrix's round-off keeps it near 1e-9 of them.
    double dual_tolerance = 1e-7;
    bool warm_start = false;  // from x on entry and the last solve's multipliers (same rows' count)
  };
  struct Info {
    bool ok = false;
    int iterations = 0;
    double primal = 0.0, dual = 0.0, gap = 0.0;  // residuals at the end: ∞-norms, mean sᵀz
  };

  // K+1 blocks (K ≥ 1) of the sizes given, a size may be 0, and a border of `border` variables;
  // clears the cost and the rows. For the planner's thread, not a control loop: it allocates, and
  // so does a solve (its work vectors).
  void reset(std::span<const int> block_sizes, int border);

  int blocks() const { return static_cast<int>(n_.size()); }
  int links() const { return blocks() - 1; }
  int size() const { return n_total_ + nb_; }
  int offset(int block) const { return off_[block]; }
  int linkSize(int link) const { return n_[link] + n_[link + 1]; }
  int borderOffset() const { return n_total_; }

  // Cost terms over link k's variables [x_k; x_{k+1}] (P symmetric), and on border variable i.
  void addLinkCost(int link, const Eigen::Ref<const Eigen::MatrixXd>& P, const Eigen::Ref<const Eigen::VectorXd>& q);
  void addBorderCost(int i, double p, double q);

  // aᵀ[x_k; x_{k+1}] + c·b_i ≤ d; link −1 for a row on b_i alone (a empty), border −1 for none.
  void addRow(int link, const Eigen::Ref<const Eigen::VectorXd>& a, int border, double c, double d);
  int rows() const;
  // The rows added so far stay; clearUnfixedRows() drops those added after (the SQP's changing
  // rows over its constant ones).
  void markRowsFixed();
  void clearUnfixedRows();

  // The minimizer of the cost alone.
  void costMinimum(Eigen::VectorXd& x);
  // The QP's minimizer, written to x; x on entry is the start with warm_start, else unused. ok is
  // false when the iterations ran out before the residuals met the tolerance (x is then the last
  // iterate).
  Info solve(Eigen::VectorXd& x, const Options& options);
  Info solve(Eigen::VectorXd& x);  // with the default options

 private:
  // The rows of one link (or of the border alone: a has no columns, and no products are taken
  // with it), a's rows contiguous so that the products with them are matrix products.
  struct RowSet {
    Eigen::MatrixXd a;  // capacity × the link's size
    std::vector<int> border;
    std::vector<double> c, d;
    int count = 0, fixed = 0;
  };

  void indexRows();  // row_at_ for the rows there are
  void multiplyC(const Eigen::VectorXd& x, Eigen::VectorXd& out) const;  // out = Cx, rows in order
  void multiplyP(const Eigen::VectorXd& x, Eigen::VectorXd& out) const;
  void addCTranspose(const Eigen::VectorXd& z, Eigen::VectorXd& out) const;  // out += Cᵀz
  // Factors P + Cᵀ diag(w) C; false if it is not positive definite.
  bool factor(const Eigen::VectorXd& w);
  void solveFactored(Eigen::VectorXd& r) const;  // r ← (P + CᵀWC)⁻¹ r
  void solveChain(Eigen::Ref<Eigen::MatrixXd> r) const;  // the chain part alone, in place

  std::vector<int> n_, off_;
  int n_total_ = 0, nb_ = 0;
  std::vector<Eigen::MatrixXd> P_link_;  // per link, (n_k + n_{k+1})²
  Eigen::VectorXd q_, p_border_;
  double cost_scale_ = 1.0;  // the solve's factor on P and q
  Eigen::VectorXd z_last_;   // the last converged solve's multipliers, for a warm start
  std::vector<RowSet> link_rows_;  // per link; the border-only rows last
  std::vector<int> row_at_;        // where each set's rows start in the solve's row order
  Eigen::MatrixXd scaled_, P_work_;  // one link's √w-scaled rows and its P + AᵀWA

  // The factorization: per block L_k (Cholesky of the block after elimination) and
  // U_k = L_k⁻¹ B_k (B_k: the coupling of blocks k and k+1); the border's F = K⁻¹E and the
  // Cholesky of its Schur complement.
  std::vector<Eigen::MatrixXd> D_, B_;
  std::vector<Eigen::LLT<Eigen::MatrixXd>> llt_;
  Eigen::MatrixXd E_, F_, S_;
  Eigen::LLT<Eigen::MatrixXd> llt_border_;
  mutable Eigen::VectorXd tmp_;
};

}  // namespace pronk::planning
