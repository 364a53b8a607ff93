#pragma once
// Normal equations of the batch calibration. The unknowns split into n trajectory parameters
// (spline control points: each row touches a few consecutive ones, so their block is banded) and
// g global ones (per-radar biases, clock offsets, range biases, the drone height), coupled to all:
//   H = [A C; C' D],  A: n x n banded (half-bandwidth b),  C: n x g,  D: g x g.
// Band Cholesky of A, then the Schur complement S = D - C' A^-1 C for the globals: O(n (b + g)^2).

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace fmcwnet::calibration {

class ArrowNormalEquations {
 public:
  ArrowNormalEquations(int n, int bandwidth, int g);

  int band_size() const { return n_; }
  int global_size() const { return g_; }
  void set_zero();

  // Adds weight * j j' to H and weight * j * r to the right-hand side for one residual r whose
  // Jacobian row j has `len` (<= bandwidth + 1) entries jb on band parameters first.. and `ng`
  // entries jg on the global parameters gi[].
  void add_row(int first, const double* jb, int len, const int* gi, const double* jg, int ng,
               double weight, double r);

  // Rows with bandwidth + 1 = 8 band entries and one `first` in a row (plots sorted by time share a
  // spline segment) are summed in a dense 8 x 8 block first, then added to the band at once.
  // Factorizes H + lambda * diag(H) (Levenberg-Marquardt). False when not positive definite.
  bool factorize(double lambda);
  // The step dx solving (damped) H dx = rhs: band parameters first, then globals.
  Eigen::VectorXd solve() const;
  // The right-hand side J' W r (after factorize: every row added).
  const Eigen::VectorXd& rhs() const { return rhs_; }
  // The globals' block of H^-1 (inverse of the Schur complement) from the last factorization.
  Eigen::MatrixXd global_covariance() const;

  // Entries of H^-1 on the pattern of the factor (Takahashi recursion); needs a factorization.
  void compute_selected_inverse();
  // j' H^-1 j for a row given as in add_row (after compute_selected_inverse).
  double inverse_quadratic_form(int first, const double* jb, int len, const int* gi,
                                const double* jg, int ng) const;

 private:
  static constexpr int kBlock = 8;
  void flush();
  double& band(int i, int j) { return a_(i - j, j); }  // i >= j, i - j <= b
  double zband(int i, int j) const { return i >= j ? zb_(i - j, j) : zb_(j - i, i); }

  int n_, b_, g_;
  Eigen::MatrixXd a_;       // (b+1) x n lower band of A: a_(i-j, j) = A(i, j)
  Eigen::MatrixXd c_;       // n x g
  Eigen::MatrixXd d_;       // g x g
  Eigen::VectorXd rhs_;     // n + g
  int pending_first_ = -1;  // the dense block being summed (-1: none)
  Eigen::Matrix<double, kBlock, kBlock> pending_h_;
  Eigen::Matrix<double, kBlock, 1> pending_g_;
  Eigen::Matrix<double, kBlock, Eigen::Dynamic> pending_c_;  // its rows of C
  Eigen::MatrixXd l_;  // band Cholesky factor of damped A, same layout as a_
  Eigen::MatrixXd w_;  // L^-1 C
  // Factorized once on 0 x 0 so that info() is defined before the first factorization (Eigen leaves
  // it uninitialized, and moving the equations copies it: UBSan's invalid-enum load).
  Eigen::LLT<Eigen::MatrixXd> schur_{Eigen::MatrixXd()};
  Eigen::MatrixXd zb_, zc_, zd_;   // selected inverse: band, border, corner
  mutable int zblock_first_ = -1;  // dense copy of the last band block used
  mutable Eigen::Matrix<double, kBlock, kBlock> zblock_;
};

}  // namespace fmcwnet::calibration
