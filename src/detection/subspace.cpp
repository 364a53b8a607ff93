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
  std::vector<double> lam(eigenvalues.data(), eigenvalues.data() + m);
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
  std::vector<double> dg(n), dl(n - 1), du(n - 1), du2(std::max(n - 2, 0), 0.0);
  std::vector<bool> swapped(n - 1, false);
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
      swapped[i] = true;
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
  FMCWNET_REQUIRE(R.rows() == R.cols() && R.rows() >= 1,
                  "hermitian_eig: R must be square and non-empty");
  FMCWNET_REQUIRE(R.allFinite(), "hermitian_eig: R has non-finite entries");
  tri_.compute(R);
  diag_ = tri_.diagonal();
  sub_ = tri_.subDiagonal();
  // Eigen's tridiagonal QR deflates on (sub / eps)^2 <= |d_i| + |d_i+1|, which is not scale
  // invariant: compute() scales to a unit maximum first, computeFromTridiagonal does not, so this
  // does (a cube scaled by 1e-20 gave other eigenvalues, model orders and detections).
  double scale = std::max(diag_.cwiseAbs().maxCoeff(), sub_.size() ? sub_.cwiseAbs().maxCoeff() : 0.0);
  if (!(scale > 0.0)) scale = 1.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  es.computeFromTridiagonal(diag_ / scale, sub_ / scale, Eigen::EigenvaluesOnly);  // ascending
  FMCWNET_REQUIRE(es.info() == Eigen::Success,
                  "hermitian_eig: the eigen-decomposition did not converge");
  values_ = es.eigenvalues().reverse() * scale;
}

Eigen::MatrixXcd HermitianEigensystem::leading_vectors(int count) const {
  const int n = static_cast<int>(values_.size());
  FMCWNET_REQUIRE(count >= 0 && count <= n,
                  "hermitian_eig: " << count << " eigenvectors asked of " << n);
  const double scale = std::max(values_.cwiseAbs().maxCoeff(), 1e-300);
  const double tiny = 1e-15 * scale, cluster = 1e-3 * scale;
  Eigen::MatrixXd V(n, count);
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd x(n);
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
  return tri_.matrixQ() * V.cast<std::complex<double>>();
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
