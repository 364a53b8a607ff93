#include "fmcwnet/detection/subspace.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

// Criterion values for k = 0 .. m-1: likelihood_weight * snapshots (m-k) ln(a_k / g_k) +
// penalty(k).
int minimize_criterion(const Eigen::VectorXd& eigenvalues, double snapshots,
                       double likelihood_weight, const std::function<double(int, int)>& penalty) {
  const int m = static_cast<int>(eigenvalues.size());
  FMCWNET_REQUIRE(m >= 1, "model order: no eigenvalues");
  FMCWNET_REQUIRE(std::isfinite(snapshots) && snapshots >= 1.0,
                  "model order: snapshots must be >= 1, got " << snapshots);
  thread_local std::vector<double> lam;  // the thread's scratch, kept
  lam.assign(eigenvalues.data(), eigenvalues.data() + m);
  for (double v : lam) FMCWNET_REQUIRE(std::isfinite(v), "model order: eigenvalues must be finite");
  std::sort(lam.begin(), lam.end(), std::greater<double>());
  const double floor = std::max(lam.front(), 0.0) * 1e-14 + 1e-300;
  for (double& v : lam) v = std::max(v, floor);
  int best = 0;
  double best_value = 0.0;
  for (int k = 0; k < m; ++k) {
    double sum = 0.0, log_sum = 0.0;
    for (int i = k; i < m; ++i) {
      sum += lam[i];
      log_sum += std::log(lam[i]);
    }
    const int n = m - k;
    const double log_ratio = std::log(sum / n) - log_sum / n;  // ln(a_k / g_k) >= 0
    const double value = likelihood_weight * snapshots * n * log_ratio + penalty(k, m);
    if (k == 0 || value < best_value) {
      best = k;
      best_value = value;
    }
  }
  return best;
}

}  // namespace

namespace {

// Solves (T - lambda I) x = b in place for the symmetric tridiagonal T (diagonal d, off-diagonal
// e) by Gaussian elimination with partial pivoting (LAPACK dgttrf/dgttrs); zero pivots are
// replaced by `tiny` (inverse iteration wants the near-singular solve).
void tridiagonal_solve(const Eigen::VectorXd& d, const Eigen::VectorXd& e, double lambda,
                       double tiny, Eigen::VectorXd& b) {
  const int n = static_cast<int>(d.size());
  if (n == 1) {
    const double p = d(0) - lambda;
    b(0) /= std::abs(p) > tiny ? p : tiny;
    return;
  }
  thread_local std::vector<double> dg, dl, du, du2;  // the thread's scratch, kept
  thread_local std::vector<char> swapped;
  dg.resize(n), dl.resize(n - 1), du.resize(n - 1);
  du2.assign(std::max(n - 2, 0), 0.0);
  swapped.assign(n - 1, 0);
  for (int i = 0; i < n; ++i) dg[i] = d(i) - lambda;
  for (int i = 0; i + 1 < n; ++i) dl[i] = du[i] = e(i);
  for (int i = 0; i + 1 < n; ++i) {
    if (std::abs(dg[i]) >= std::abs(dl[i])) {
      if (std::abs(dg[i]) < tiny) dg[i] = tiny;
      const double f = dl[i] / dg[i];
      dl[i] = f;
      dg[i + 1] -= f * du[i];
    } else {
      const double f = dg[i] / dl[i];
      dg[i] = dl[i];
      dl[i] = f;
      const double t = du[i];
      du[i] = dg[i + 1];
      dg[i + 1] = t - f * dg[i + 1];
      if (i + 2 < n) {
        du2[i] = du[i + 1];
        du[i + 1] = -f * du[i + 1];
      }
      swapped[i] = 1;
    }
  }
  if (std::abs(dg[n - 1]) < tiny) dg[n - 1] = tiny;
  for (int i = 0; i + 1 < n; ++i) {  // L
    if (swapped[i]) {
      const double t = b(i);
      b(i) = b(i + 1);
      b(i + 1) = t - dl[i] * b(i);
    } else {
      b(i + 1) -= dl[i] * b(i);
    }
  }
  b(n - 1) /= dg[n - 1];  // U
  b(n - 2) = (b(n - 2) - du[n - 2] * b(n - 1)) / dg[n - 2];
  for (int i = n - 3; i >= 0; --i) b(i) = (b(i) - du[i] * b(i + 1) - du2[i] * b(i + 2)) / dg[i];
}

}  // namespace

HermitianEigensystem::HermitianEigensystem(const Eigen::MatrixXcd& R) {
  compute(R);
}

void HermitianEigensystem::compute(const Eigen::MatrixXcd& R) {
  FMCWNET_REQUIRE(R.rows() == R.cols() && R.rows() >= 1,
                  "hermitian_eig: R must be square and non-empty");
  FMCWNET_REQUIRE(R.allFinite(), "hermitian_eig: R has non-finite entries");
  // Tridiagonalization::compute's own steps, on kept storage (its householderCoefficients()
  // returns a copy): R = Q T Q^H packed in place, T's diagonals real.
  packed_ = R;
  hcoeffs_.resize(R.rows() - 1);
  Eigen::internal::tridiagonalization_inplace(packed_, hcoeffs_);
  diag_ = packed_.diagonal().real();
  sub_ = packed_.diagonal<-1>().real();
  // Eigen's tridiagonal QR deflates on (sub / eps)^2 <= |d_i| + |d_i+1|, which is not scale
  // invariant: compute() scales to a unit maximum first, computeFromTridiagonal does not, so this
  // does (a cube scaled by 1e-20 gave other eigenvalues, model orders and detections).
  double scale =
      std::max(diag_.cwiseAbs().maxCoeff(), sub_.size() ? sub_.cwiseAbs().maxCoeff() : 0.0);
  if (!(scale > 0.0)) scale = 1.0;
  scaled_diag_ = diag_ / scale;
  scaled_sub_ = sub_ / scale;
  solver_.computeFromTridiagonal(scaled_diag_, scaled_sub_, Eigen::EigenvaluesOnly);  // ascending
  FMCWNET_REQUIRE(solver_.info() == Eigen::Success,
                  "hermitian_eig: the eigen-decomposition did not converge");
  values_ = solver_.eigenvalues().reverse() * scale;
}

Eigen::MatrixXcd HermitianEigensystem::leading_vectors(int count) const {
  Eigen::MatrixXcd out;
  leading_vectors(count, out);
  return out;
}

void HermitianEigensystem::leading_vectors(int count, Eigen::MatrixXcd& out) const {
  FMCWNET_REQUIRE(count >= 0 && count <= values_.size(),
                  "hermitian_eig: " << count << " eigenvectors asked of " << values_.size());
  out.resize(values_.size(), count);
  leading_vectors(count, Eigen::Ref<Eigen::MatrixXcd>(out));
}

void HermitianEigensystem::leading_vectors(int count, Eigen::Ref<Eigen::MatrixXcd> out) const {
  const int n = static_cast<int>(values_.size());
  FMCWNET_REQUIRE(count >= 0 && count <= n,
                  "hermitian_eig: " << count << " eigenvectors asked of " << n);
  FMCWNET_REQUIRE(out.rows() == n && out.cols() == count,
                  "hermitian_eig: the output block is " << out.rows() << " x " << out.cols()
                                                        << ", expected " << n << " x " << count);
  const double scale = std::max(values_.cwiseAbs().maxCoeff(), 1e-300);
  const double tiny = 1e-15 * scale, cluster = 1e-3 * scale;
  // n x n once (the columns used vary with count: no reallocation when it changes)
  if (vectors_.rows() != n) vectors_.resize(n, n);
  auto V = vectors_.leftCols(count);
  Eigen::VectorXd& x = iterate_;
  x.resize(n);
  for (int k = 0; k < count; ++k) {
    for (int i = 0; i < n; ++i)
      x(i) = 1.0 + 0.5 * std::sin(1.0 + 0.7 * i + 0.3 * k);  // fixed start
    for (int iter = 0; iter < 3; ++iter) {
      tridiagonal_solve(diag_, sub_, values_(k), tiny, x);
      for (int j = 0; j < k; ++j)  // keep a cluster of close eigenvalues orthonormal
        if (std::abs(values_(j) - values_(k)) < cluster) x -= V.col(j).dot(x) * V.col(j);
      x.normalize();
    }
    V.col(k) = x;
  }
  // Q v, one vector at a time with Q's reflectors applied in place (Eigen's HouseholderSequence
  // product allocates temporaries per call): Q = H_0 ... H_{n-2}, H_j = I - tau_j w_j w_j^H on
  // the entries j+1 .. n-1, w_j = (1, packed(j+2 .. n-1, j)), tau_j = conj(hCoeffs(j)) as
  // Tridiagonalization::matrixQ() defines it; applied last to first.
  const Eigen::MatrixXcd& packed = packed_;
  const Eigen::VectorXcd& tau = hcoeffs_;
  for (int k = 0; k < count; ++k) {
    column_ = V.col(k).cast<std::complex<double>>();
    for (int j = n - 2; j >= 0; --j) {
      const std::complex<double> t = std::conj(tau(j));
      const int len = n - j - 2;  // the essential part's length
      if (t == 0.0) continue;
      if (len == 0) {
        column_(j + 1) *= 1.0 - t;
        continue;
      }
      const auto w = packed.col(j).segment(j + 2, len);
      const std::complex<double> s = w.dot(column_.segment(j + 2, len)) + column_(j + 1);
      column_(j + 1) -= t * s;
      column_.segment(j + 2, len) -= (t * s) * w;
    }
    out.col(k) = column_;
  }
}

EigenDecomposition hermitian_eig(const Eigen::MatrixXcd& R) {
  FMCWNET_REQUIRE(R.rows() == R.cols() && R.rows() >= 1,
                  "hermitian_eig: R must be square and non-empty");
  FMCWNET_REQUIRE(R.allFinite(), "hermitian_eig: R has non-finite entries");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(R);  // ascending
  FMCWNET_REQUIRE(es.info() == Eigen::Success,
                  "hermitian_eig: the eigen-decomposition did not converge");
  return {es.eigenvalues().reverse(), es.eigenvectors().rowwise().reverse()};
}

int mdl_order(const Eigen::VectorXd& eigenvalues, double snapshots) {  // Wax & Kailath 1985, MDL
  return minimize_criterion(eigenvalues, snapshots, 1.0, [&](int k, int m) {
    return 0.5 * k * (2.0 * m - k) * std::log(snapshots);
  });
}

int aic_order(const Eigen::VectorXd& eigenvalues, double snapshots) {  // Wax & Kailath 1985, AIC
  return minimize_criterion(eigenvalues, snapshots, 2.0,
                            [](int k, int m) { return 2.0 * k * (2.0 * m - k); });
}

int model_order(const Eigen::VectorXd& eigenvalues, double snapshots, const ModelOrderOptions& o) {
  const int m = static_cast<int>(eigenvalues.size());
  switch (o.rule) {
    case OrderRule::kMdl:
      return mdl_order(eigenvalues, snapshots);
    case OrderRule::kAic:
      return aic_order(eigenvalues, snapshots);
    case OrderRule::kFixed:
      break;
  }
  FMCWNET_REQUIRE(
      o.fixed >= 1 && o.fixed < m,
      "model_order: a fixed K must be in [1, L1*L2*L3 - 1 = " << m - 1 << "], got " << o.fixed);
  return o.fixed;
}

}  // namespace fmcwnet::detection
