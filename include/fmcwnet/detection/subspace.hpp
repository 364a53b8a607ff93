#pragma once
// Eigen-decomposition of the smoothed autocorrelation into signal and noise subspaces (eq. (18),
// Choi 2018) and the model order K by MDL (Wax & Kailath 1985, the paper's choice) or AIC.

#include <Eigen/Dense>

namespace fmcwnet::detection {

enum class OrderRule { kMdl, kAic, kFixed };

struct ModelOrderOptions {
  OrderRule rule = OrderRule::kMdl;
  int fixed = 1;  // K for kFixed, 1 <= K < L1 L2 L3
};

struct EigenDecomposition {
  Eigen::VectorXd values;    // descending
  Eigen::MatrixXcd vectors;  // columns, in the same order (orthonormal)
};

// Hermitian EVD for the signal subspace: Householder tridiagonalization R = Q T Q^H
// (Eigen::Tridiagonalization), the eigenvalues of the real symmetric tridiagonal T (implicit QR,
// Eigen), and only the leading eigenvectors (the signal subspace needs K << m of them): inverse
// iteration on T - lambda I (tridiagonal LU with partial pivoting), Gram-Schmidt within clusters of
// close eigenvalues, back-transformed as Q v. Throws on non-finite input.
//
// Construct once and compute() frame after frame: the storage is reused (no allocation once the
// size has been seen). Not thread-safe:
// one object per thread.
class HermitianEigensystem {
 public:
  HermitianEigensystem() = default;
  explicit HermitianEigensystem(const Eigen::MatrixXcd& R);
  void compute(const Eigen::MatrixXcd& R);
  const Eigen::VectorXd& values() const { return values_; }      // descending
  Eigen::MatrixXcd leading_vectors(int count) const;             // the `count` leading, as columns
  void leading_vectors(int count, Eigen::MatrixXcd& out) const;  // the same into `out`
  // into a block of n rows and `count` columns (e.g. the leading columns of an n x n buffer)
  void leading_vectors(int count, Eigen::Ref<Eigen::MatrixXcd> out) const;

 private:
  Eigen::MatrixXcd packed_;  // Householder tridiagonalization of R, packed (Eigen's layout)
  Eigen::VectorXcd hcoeffs_;
  Eigen::VectorXd diag_, sub_;                // T
  Eigen::VectorXd scaled_diag_, scaled_sub_;  // T at a unit maximum
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  Eigen::VectorXd values_;
  mutable Eigen::MatrixXd vectors_;  // scratch of leading_vectors
  mutable Eigen::VectorXd iterate_;
  mutable Eigen::VectorXcd column_;
};

// The whole decomposition (Eigen::SelfAdjointEigenSolver), sorted descending.
EigenDecomposition hermitian_eig(const Eigen::MatrixXcd& R);

// Information criteria on m eigenvalues (any order) from `snapshots` (effective) snapshots, with
// g_k, a_k the geometric and arithmetic means of the m - k smallest eigenvalues:
//   MDL(k) = -snapshots (m - k) ln(g_k / a_k) + k (2m - k) ln(snapshots) / 2,
//   AIC(k) = -2 snapshots (m - k) ln(g_k / a_k) + 2 k (2m - k),
// minimized over k = 0 .. m - 1. Eigenvalues below 1e-14 of the largest count as that floor.
int mdl_order(const Eigen::VectorXd& eigenvalues, double snapshots);
int aic_order(const Eigen::VectorXd& eigenvalues, double snapshots);

// K by the rule (kFixed: options.fixed, checked against m).
int model_order(const Eigen::VectorXd& eigenvalues, double snapshots, const ModelOrderOptions& o);

}  // namespace fmcwnet::detection
