#include "fmcwnet/detection/subspace.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

// Criterion values for k = 0 .. m-1: likelihood_weight * snapshots (m-k) ln(a_k / g_k) + penalty(k).
int minimize_criterion(const Eigen::VectorXd& eigenvalues, double snapshots, double likelihood_weight,
                       const std::function<double(int, int)>& penalty) {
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

HermitianEigensystem::HermitianEigensystem(const Eigen::MatrixXcd& R) {
  FMCWNET_REQUIRE(R.rows() == R.cols() && R.rows() >= 1, "hermitian_eig: R must be square and non-empty");
  FMCWNET_REQUIRE(R.allFinite(), "hermitian_eig: R has non-finite entries");
  tri_.compute(R);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  es.computeFromTridiagonal(tri_.diagonal(), tri_.subDiagonal(), Eigen::ComputeEigenvectors);  // ascending
  FMCWNET_REQUIRE(es.info() == Eigen::Success, "hermitian_eig: the eigen-decomposition did not converge");
  values_ = es.eigenvalues().reverse();
  tri_vectors_ = es.eigenvectors().rowwise().reverse();
}

Eigen::MatrixXcd HermitianEigensystem::leading_vectors(int count) const {
  FMCWNET_REQUIRE(count >= 0 && count <= values_.size(),
                  "hermitian_eig: " << count << " eigenvectors asked of " << values_.size());
  return tri_.matrixQ() * tri_vectors_.leftCols(count).cast<std::complex<double>>();
}

EigenDecomposition hermitian_eig(const Eigen::MatrixXcd& R) {
  const HermitianEigensystem e(R);
  return {e.values(), e.leading_vectors(static_cast<int>(e.values().size()))};
}

int mdl_order(const Eigen::VectorXd& eigenvalues, double snapshots) {  // Wax & Kailath 1985, MDL
  return minimize_criterion(eigenvalues, snapshots, 1.0,
                            [&](int k, int m) { return 0.5 * k * (2.0 * m - k) * std::log(snapshots); });
}

int aic_order(const Eigen::VectorXd& eigenvalues, double snapshots) {  // Wax & Kailath 1985, AIC
  return minimize_criterion(eigenvalues, snapshots, 2.0, [](int k, int m) { return 2.0 * k * (2.0 * m - k); });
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
  FMCWNET_REQUIRE(o.fixed >= 1 && o.fixed < m, "model_order: a fixed K must be in [1, L1*L2*L3 - 1 = "
                                                    << m - 1 << "], got " << o.fixed);
  return o.fixed;
}

}  // namespace fmcwnet::detection
