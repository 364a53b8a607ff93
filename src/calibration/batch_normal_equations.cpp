#include "calibration/batch_normal_equations.hpp"

#include <algorithm>
#include <cmath>

namespace fmcwnet::calibration {

ArrowNormalEquations::ArrowNormalEquations(int n, int bandwidth, int g)
    : n_(n), b_(bandwidth), g_(g) {
  a_.resize(b_ + 1, n_);
  c_.resize(n_, g_);
  d_.resize(g_, g_);
  rhs_.resize(n_ + g_);
  pending_c_.resize(kBlock, g_);
  set_zero();
}

void ArrowNormalEquations::set_zero() {
  pending_first_ = -1;
  a_.setZero();
  c_.setZero();
  d_.setZero();
  rhs_.setZero();
}

void ArrowNormalEquations::add_row(int first, const double* jb, int len, const int* gi,
                                   const double* jg, int ng, double weight, double r) {
  if (len == kBlock && b_ + 1 >= kBlock) {
    if (first != pending_first_) {
      flush();
      pending_first_ = first;
      pending_h_.setZero();
      pending_g_.setZero();
      pending_c_.setZero();
    }
    const Eigen::Map<const Eigen::Matrix<double, kBlock, 1>> j(jb);
    pending_h_.noalias() += (weight * j) * j.transpose();
    pending_g_ += (weight * r) * j;
    for (int q = 0; q < ng; ++q) pending_c_.col(gi[q]) += (weight * jg[q]) * j;
  } else {
    for (int p = 0; p < len; ++p) {
      const double wp = weight * jb[p];
      if (wp == 0.0) continue;
      for (int q = p; q < len; ++q) band(first + q, first + p) += wp * jb[q];
      for (int q = 0; q < ng; ++q) c_(first + p, gi[q]) += wp * jg[q];
      rhs_(first + p) += wp * r;
    }
  }
  for (int p = 0; p < ng; ++p) {
    const double wp = weight * jg[p];
    for (int q = 0; q < ng; ++q) d_(gi[p], gi[q]) += wp * jg[q];
    rhs_(n_ + gi[p]) += wp * r;
  }
}

void ArrowNormalEquations::flush() {
  if (pending_first_ < 0) return;
  for (int p = 0; p < kBlock; ++p) {
    for (int q = p; q < kBlock; ++q)
      band(pending_first_ + q, pending_first_ + p) += pending_h_(q, p);
    rhs_(pending_first_ + p) += pending_g_(p);
  }
  c_.middleRows(pending_first_, kBlock) += pending_c_;
  pending_first_ = -1;
}

bool ArrowNormalEquations::factorize(double lambda) {
  flush();
  // Tiny absolute floor: a parameter without information gets a zero step, not a failure.
  constexpr double kFloor = 1e-12;
  l_ = a_;
  l_.row(0) = l_.row(0) * (1.0 + lambda);
  l_.row(0).array() += kFloor;
  for (int j = 0; j < n_; ++j) {
    const int k0 = std::max(0, j - b_);
    double djj = l_(0, j);
    for (int k = k0; k < j; ++k) djj -= l_(j - k, k) * l_(j - k, k);
    if (!(djj > 0.0)) return false;
    const double ljj = std::sqrt(djj);
    l_(0, j) = ljj;
    const int i1 = std::min(n_ - 1, j + b_);
    for (int i = j + 1; i <= i1; ++i) {
      double s = l_(i - j, j);
      for (int k = std::max(0, i - b_); k < j; ++k) s -= l_(i - k, k) * l_(j - k, k);
      l_(i - j, j) = s / ljj;
    }
  }
  // W = L^-1 C by forward substitution.
  w_ = c_;
  for (int i = 0; i < n_; ++i) {
    for (int k = std::max(0, i - b_); k < i; ++k) w_.row(i) -= l_(i - k, k) * w_.row(k);
    w_.row(i) /= l_(0, i);
  }
  if (g_ == 0) return true;
  Eigen::MatrixXd s = d_;
  s.diagonal() = s.diagonal() * (1.0 + lambda);
  s.diagonal().array() += kFloor;
  s.noalias() -= w_.transpose() * w_;
  schur_.compute(s);
  return schur_.info() == Eigen::Success;
}

Eigen::VectorXd ArrowNormalEquations::solve() const {
  Eigen::VectorXd y(n_);
  for (int i = 0; i < n_; ++i) {
    double s = rhs_(i);
    for (int k = std::max(0, i - b_); k < i; ++k) s -= l_(i - k, k) * y(k);
    y(i) = s / l_(0, i);
  }
  Eigen::VectorXd x(n_ + g_);
  if (g_ > 0) {
    const Eigen::VectorXd x2 = schur_.solve(rhs_.tail(g_) - w_.transpose() * y);
    x.tail(g_) = x2;
    y.noalias() -= w_ * x2;
  }
  for (int i = n_ - 1; i >= 0; --i) {
    double s = y(i);
    const int k1 = std::min(n_ - 1, i + b_);
    for (int k = i + 1; k <= k1; ++k) s -= l_(k - i, i) * x(k);
    x(i) = s / l_(0, i);
  }
  return x;
}

Eigen::MatrixXd ArrowNormalEquations::global_covariance() const {
  if (g_ == 0) return Eigen::MatrixXd(0, 0);
  return schur_.solve(Eigen::MatrixXd::Identity(g_, g_));
}

void ArrowNormalEquations::compute_selected_inverse() {
  // Full factor F = [L 0; W' Ls]; Z = H^-1 satisfies, for j >= i,
  //   Z(i,j) = (delta_ij / F(i,i) - sum_{k>i} F(k,i) Z(k,j)) / F(i,i).
  zblock_first_ = -1;
  zd_ = global_covariance();
  zc_.setZero(n_, g_);
  zb_.setZero(b_ + 1, n_);
  for (int i = n_ - 1; i >= 0; --i) {
    const int k1 = std::min(n_ - 1, i + b_);
    const double fii = l_(0, i);
    // Border entries Z(i, n+q).
    for (int q = 0; q < g_; ++q) {
      double s = 0.0;
      for (int k = i + 1; k <= k1; ++k) s += l_(k - i, i) * zc_(k, q);
      for (int p = 0; p < g_; ++p) s += w_(i, p) * zd_(p, q);
      zc_(i, q) = -s / fii;
    }
    // Band entries Z(i, j), j = k1 .. i+1, then the diagonal.
    for (int j = k1; j > i; --j) {
      double s = 0.0;
      for (int k = i + 1; k <= k1; ++k) s += l_(k - i, i) * zband(k, j);
      for (int p = 0; p < g_; ++p) s += w_(i, p) * zc_(j, p);
      zb_(j - i, i) = -s / fii;
    }
    double s = 0.0;
    for (int k = i + 1; k <= k1; ++k) s += l_(k - i, i) * zb_(k - i, i);
    for (int p = 0; p < g_; ++p) s += w_(i, p) * zc_(i, p);
    zb_(0, i) = (1.0 / fii - s) / fii;
  }
}

double ArrowNormalEquations::inverse_quadratic_form(int first, const double* jb, int len,
                                                    const int* gi, const double* jg, int ng) const {
  double s = 0.0;
  if (len == kBlock && first + kBlock <= n_) {  // rows in time order share the band block
    if (first != zblock_first_) {
      for (int p = 0; p < kBlock; ++p)
        for (int q = 0; q <= p; ++q) zblock_(p, q) = zblock_(q, p) = zb_(p - q, first + q);
      zblock_first_ = first;
    }
    const Eigen::Map<const Eigen::Matrix<double, kBlock, 1>> j(jb);
    s = j.dot(zblock_ * j);
  } else {
    for (int p = 0; p < len; ++p)
      for (int q = 0; q < len; ++q) s += jb[p] * jb[q] * zband(first + p, first + q);
  }
  for (int q = 0; q < ng; ++q) {
    double c = 0.0;
    for (int p = 0; p < len; ++p) c += jb[p] * zc_(first + p, gi[q]);
    s += 2.0 * jg[q] * c;
    for (int p = 0; p < ng; ++p) s += jg[p] * jg[q] * zd_(gi[p], gi[q]);
  }
  return s;
}

}  // namespace fmcwnet::calibration
