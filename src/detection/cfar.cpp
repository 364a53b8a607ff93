#include "fmcwnet/detection/cfar.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include "core/parallel.hpp"
#include "core/stable_sort.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

// Solves f(alpha) = target for a decreasing f with f(0) = 1, by bisection on log(alpha).
double solve_decreasing(const std::function<double(double)>& f, double target) {
  double lo = 0.0, hi = 1.0;
  while (f(hi) > target) {
    lo = hi;
    hi *= 2.0;
    FMCWNET_REQUIRE(hi < 1e300, "cfar: no threshold factor reaches pfa " << target);
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
    const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
    (f(mid) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// log of the Gamma(L, 1) survival function S_L(y) = exp(-y) sum_{i<L} y^i / i!.
double log_survival(int L, double y) {
  if (y <= 0.0) return 0.0;
  double term = 1.0, s = 1.0;
  for (int i = 1; i < L; ++i) {
    term *= y / i;
    s += term;
  }
  return -y + std::log(s);
}

// Grid of the density of the k-th smallest of M iid Gamma(L, 1) values (Simpson weights folded in).
struct OrderDensity {
  std::vector<double> y, weight;
};

OrderDensity order_density(int M, int k, int L) {
  const double log_c =
      std::lgamma(M + 1.0) - std::lgamma(static_cast<double>(k)) - std::lgamma(M - k + 1.0);
  auto log_density = [&](double y) {
    const double log_s = log_survival(L, y);
    const double F = -std::expm1(log_s);
    if (!(F > 0.0)) return -std::numeric_limits<double>::infinity();
    const double log_f = (L - 1) * std::log(y) - y - std::lgamma(static_cast<double>(L));
    return log_c + (k - 1) * std::log(F) + (M - k) * log_s + log_f;
  };
  // Coarse scan for the support (log density within 60 of its peak), then Simpson on it.
  double top = 1.0;
  while (log_survival(L, top) > -120.0) top *= 1.5;
  const int coarse = 4000;
  std::vector<double> lv(coarse + 1);
  double peak = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= coarse; ++i) peak = std::max(peak, lv[i] = log_density(top * i / coarse));
  int lo = coarse, hi = 0;
  for (int i = 0; i <= coarse; ++i)
    if (lv[i] > peak - 60.0) {
      lo = std::min(lo, i);
      hi = std::max(hi, i);
    }
  const double a = top * std::max(lo - 1, 0) / coarse, b = top * std::min(hi + 1, coarse) / coarse;
  const int n = 2000;  // even
  const double h = (b - a) / n;
  OrderDensity d;
  for (int i = 0; i <= n; ++i) {
    const double simpson = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    d.y.push_back(a + i * h);
    d.weight.push_back(simpson * h / 3.0 * std::exp(log_density(a + i * h)));
  }
  return d;
}

// Threshold factors are pure functions of (kind, pfa, cells, rank, elements): cached per process.
double cached_factor(CfarKind kind, double pfa, double cells, int rank, int L) {
  static std::mutex mutex;
  static std::map<std::tuple<int, double, double, int, int>, double> cache;
  const auto key = std::make_tuple(static_cast<int>(kind), pfa, cells, rank, L);
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = cache.find(key);
    if (it != cache.end()) return it->second;
  }
  const double alpha = kind == CfarKind::kCellAveraging
                           ? ca_cfar_factor(pfa, cells, L)
                           : os_cfar_factor(pfa, static_cast<int>(cells), rank, L);
  std::lock_guard<std::mutex> lock(mutex);
  return cache[key] = alpha;
}

// k-th smallest (0-based) of v[0..n), v is scratch. Quickselect with branchless partitions around
// `guess` first (the previous cell's statistic: neighbouring cells share most training cells, so it
// splits near k), then around medians of three.
double select_kth(std::vector<double>& v, std::vector<double>& lo, std::vector<double>& hi, int k,
                  double guess) {
  int n = static_cast<int>(v.size());
  double pivot = guess;
  lo.resize(v.size());
  hi.resize(v.size());
  while (n > 16) {
    int nl = 0, nh = 0;
    for (int i = 0; i < n; ++i) {
      const double x = v[i];
      lo[nl] = x;
      nl += x < pivot;
      hi[nh] = x;
      nh += x > pivot;
    }
    if (k < nl) {
      std::copy(lo.begin(), lo.begin() + nl, v.begin());
      n = nl;
    } else if (k < n - nh) {
      return pivot;
    } else {
      k -= n - nh;
      std::copy(hi.begin(), hi.begin() + nh, v.begin());
      n = nh;
    }
    const double a = v[0], b = v[n / 2], c = v[n - 1];
    pivot = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  std::sort(v.begin(), v.begin() + n);
  return v[k];
}

struct Geometry {
  int Gr, Gd, Tr, Td, E;  // E = Gd + Td: Doppler half-extent
};

// Squared magnitude of the noise correlation of two bins `lag` apart for a window w and FFT length
// n.
std::vector<double> correlation(const std::vector<double>& w, int n, int lags) {
  double norm = 0.0;
  for (double x : w) norm += x * x;
  std::vector<double> rho(lags + 1);
  for (int d = 0; d <= lags; ++d) {
    const std::complex<double> step = std::polar(1.0, -2.0 * kPi * d / n);
    std::complex<double> s(0.0), e(1.0);
    for (std::size_t i = 0; i < w.size(); ++i, e *= step) s += w[i] * w[i] * e;
    rho[d] = std::norm(s) / (norm * norm);
  }
  return rho;
}

// sum_{i in [a0, a1], j in [b0, b1]} rho(i - j) for a symmetric (or circular) lag table.
double pair_sum(const std::vector<double>& rho, int a0, int a1, int b0, int b1, int period) {
  double s = 0.0;
  for (int i = a0; i <= a1; ++i)
    for (int j = b0; j <= b1; ++j) {
      const int d = std::abs(i - j);
      s += rho[period > 0 ? d % period : d];
    }
  return s;
}

}  // namespace

double ca_cfar_pfa(double alpha, double M, int L) {
  FMCWNET_REQUIRE(alpha >= 0.0 && M > 0.0 && L >= 1, "ca_cfar_pfa: invalid arguments");
  const double t = alpha / M, ml = M * L;
  double pfa = 0.0;
  for (int i = 0; i < L; ++i)
    pfa += std::exp(std::lgamma(ml + i) - std::lgamma(ml) - std::lgamma(i + 1.0) + i * std::log(t) -
                    (ml + i) * std::log1p(t));
  return alpha == 0.0 ? 1.0 : pfa;
}

double ca_cfar_factor(double pfa, double M, int L) {
  FMCWNET_REQUIRE(pfa > 0.0 && pfa < 1.0, "cfar.pfa must be in (0, 1), got " << pfa);
  FMCWNET_REQUIRE(M > 0.0 && L >= 1, "ca_cfar_factor: need training cells and elements");
  if (L == 1) return M * (std::pow(pfa, -1.0 / M) - 1.0);  // (1 + alpha/M)^-M = pfa
  return solve_decreasing([&](double a) { return ca_cfar_pfa(a, M, L); }, pfa);
}

double os_cfar_pfa(double alpha, int M, int k, int L) {
  FMCWNET_REQUIRE(alpha >= 0.0 && M >= 1 && k >= 1 && k <= M && L >= 1,
                  "os_cfar_pfa: invalid arguments");
  if (L == 1) {  // Rohling: prod_{i<k} (M - i) / (M - i + alpha)
    double pfa = 1.0;
    for (int i = 0; i < k; ++i) pfa *= (M - i) / (M - i + alpha);
    return pfa;
  }
  const OrderDensity d = order_density(M, k, L);
  double pfa = 0.0;
  for (std::size_t i = 0; i < d.y.size(); ++i)
    pfa += d.weight[i] * std::exp(log_survival(L, alpha * d.y[i]));
  return pfa;
}

double os_cfar_factor(double pfa, int M, int k, int L) {
  FMCWNET_REQUIRE(pfa > 0.0 && pfa < 1.0, "cfar.pfa must be in (0, 1), got " << pfa);
  FMCWNET_REQUIRE(M >= 1 && k >= 1 && k <= M && L >= 1, "os_cfar_factor: invalid cells/rank");
  if (L == 1) return solve_decreasing([&](double a) { return os_cfar_pfa(a, M, k, 1); }, pfa);
  const OrderDensity d = order_density(M, k, L);
  auto f = [&](double a) {
    double s = 0.0;
    for (std::size_t i = 0; i < d.y.size(); ++i)
      s += d.weight[i] * std::exp(log_survival(L, a * d.y[i]));
    return s;
  };
  return solve_decreasing(f, pfa);
}

void check_cfar_options(const CfarOptions& o, int doppler_bins) {
  FMCWNET_REQUIRE(o.guard_range >= 0 && o.guard_doppler >= 0, "cfar guard cells must be >= 0");
  FMCWNET_REQUIRE(o.train_range >= 0 && o.train_doppler >= 0, "cfar training cells must be >= 0");
  FMCWNET_REQUIRE(o.train_range + o.train_doppler > 0,
                  "cfar needs training cells (train_range + train_doppler > 0)");
  FMCWNET_REQUIRE(o.pfa > 0.0 && o.pfa < 1.0, "cfar.pfa must be in (0, 1), got " << o.pfa);
  FMCWNET_REQUIRE(o.os_rank_fraction > 0.0 && o.os_rank_fraction <= 1.0,
                  "cfar.os_rank_fraction must be in (0, 1], got " << o.os_rank_fraction);
  FMCWNET_REQUIRE(o.threads >= 0, "cfar.threads must be >= 0 (0 = all cores), got " << o.threads);
  const int E = o.guard_doppler + o.train_doppler;
  FMCWNET_REQUIRE(2 * E + 1 <= doppler_bins,
                  "cfar: the Doppler window 2 (guard_doppler + train_doppler) + 1 = "
                      << 2 * E + 1 << " exceeds the " << doppler_bins << " Doppler bins");
}

namespace {

bool same_factors(const CfarOptions& a, const CfarOptions& b) {  // every field but threads
  return a.kind == b.kind && a.guard_range == b.guard_range && a.guard_doppler == b.guard_doppler &&
         a.train_range == b.train_range && a.train_doppler == b.train_doppler && a.pfa == b.pfa &&
         a.os_rank_fraction == b.os_rank_fraction;
}

}  // namespace

CfarResult cfar(const RangeDopplerMap& map, const CfarOptions& o) {
  CfarWorkspace ws;
  CfarResult res;
  cfar(map, o, ws, res);
  return res;
}

void cfar(const RangeDopplerMap& map, const CfarOptions& o, CfarWorkspace& ws, CfarResult& res) {
  check_cfar_options(o, map.doppler_bins);
  const Geometry g{o.guard_range, o.guard_doppler, o.train_range, o.train_doppler,
                   o.guard_doppler + o.train_doppler};
  const int Pf = map.doppler_bins, Nf = map.range_bins, K = map.valid_range_bins, L = map.elements;
  FMCWNET_REQUIRE(static_cast<std::size_t>(Pf) * Nf == map.power.size() && K >= 1,
                  "cfar: the map is empty or inconsistent");
  auto wrap_m = [Pf](int i) { return ((i % Pf) + Pf) % Pf; };
  const int R = g.Gr + g.Tr;  // range half-extent

  // Threshold factor per range bin (its left, right extents available); kept while the options,
  // the map's size and windows stay the same.
  const bool cached = ws.valid && same_factors(ws.options, o) && ws.doppler_bins == Pf &&
                      ws.range_bins == Nf && ws.valid_range_bins == K && ws.elements == L &&
                      ws.range_window == map.range_window &&
                      ws.doppler_window == map.doppler_window;
  if (!cached) {
    const std::vector<double> rho_r = correlation(map.range_window, Nf, 2 * R);
    const std::vector<double> rho_d = correlation(map.doppler_window, Pf, Pf - 1);
    std::map<std::pair<int, int>, std::pair<double, int>> factors;  // -> (alpha, training cells)
    auto factor = [&](int a, int b) -> std::pair<double, int> {
      auto it = factors.find({a, b});
      if (it != factors.end()) return it->second;
      // Training cells = outer rectangle minus guard rectangle (both separable in range x
      // Doppler).
      const int ga = std::min(g.Gr, a), gb = std::min(g.Gr, b);
      const int M = (a + b + 1) * (2 * g.E + 1) - (ga + gb + 1) * (2 * g.Gd + 1);
      double alpha = std::numeric_limits<double>::infinity();
      if (M > 0 && o.kind == CfarKind::kCellAveraging) {
        // sum_ij |rho_ij|^2 over training pairs = oo - 2 og + gg (o: outer, g: guard rectangle).
        const double r_oo = pair_sum(rho_r, -a, b, -a, b, 0),
                     r_og = pair_sum(rho_r, -a, b, -ga, gb, 0),
                     r_gg = pair_sum(rho_r, -ga, gb, -ga, gb, 0);
        const double d_oo = pair_sum(rho_d, -g.E, g.E, -g.E, g.E, Pf),
                     d_og = pair_sum(rho_d, -g.E, g.E, -g.Gd, g.Gd, Pf),
                     d_gg = pair_sum(rho_d, -g.Gd, g.Gd, -g.Gd, g.Gd, Pf);
        const double s = r_oo * d_oo - 2.0 * r_og * d_og + r_gg * d_gg;
        alpha =
            cached_factor(CfarKind::kCellAveraging, o.pfa, static_cast<double>(M) * M / s, 0, L);
      } else if (M > 0) {
        const int k = std::clamp(static_cast<int>(std::lround(o.os_rank_fraction * M)), 1, M);
        alpha = cached_factor(CfarKind::kOrderedStatistic, o.pfa, M, k, L);
      }
      return factors[{a, b}] = {alpha, M};
    };
    ws.per_k.resize(K);
    for (int k = 0; k < K; ++k) ws.per_k[k] = factor(std::min(R, k), std::min(R, K - 1 - k));
    ws.options = o;
    ws.doppler_bins = Pf;
    ws.range_bins = Nf;
    ws.valid_range_bins = K;
    ws.elements = L;
    ws.range_window = map.range_window;
    ws.doppler_window = map.doppler_window;
    ws.valid = true;
  }
  const std::vector<std::pair<double, int>>& per_k = ws.per_k;

  // Every cell of detected and threshold is written below (no clearing pass).
  res.detected.resize(map.power.size());
  res.threshold.resize(map.power.size());
  res.peaks.clear();
  if (o.kind == CfarKind::kCellAveraging) {
    // Summed-area sums: per row m, the Doppler sums over the whole extent |dm| <= E and over the
    // guard rows |dm| <= Gd (sliding along m, Doppler wraps), then their prefix sums along range:
    // the training sum of a cell is (outer rectangle) - (guard rectangle) in O(1).
    const std::size_t stride = static_cast<std::size_t>(K) + 1;
    ws.outer_prefix.resize(static_cast<std::size_t>(Pf) * stride);
    ws.guard_prefix.resize(static_cast<std::size_t>(Pf) * stride);
    ws.outer_rows.assign(K, 0.0);
    ws.guard_rows.assign(K, 0.0);
    double* so = ws.outer_rows.data();
    double* sg = ws.guard_rows.data();
    for (int dm = -g.E; dm <= g.E; ++dm) {
      const double* src = &map.power[static_cast<std::size_t>(wrap_m(dm)) * Nf];
      const bool guard = std::abs(dm) <= g.Gd;
      for (int k = 0; k < K; ++k) {
        so[k] += src[k];
        if (guard) sg[k] += src[k];
      }
    }
    // The row sums first (prefix[m][k + 1] = row sum at k), sliding along m ...
    for (int m = 0; m < Pf; ++m) {
      double* po = &ws.outer_prefix[m * stride];
      double* pg = &ws.guard_prefix[m * stride];
      po[0] = pg[0] = 0.0;
      std::copy(so, so + K, po + 1);
      std::copy(sg, sg + K, pg + 1);
      if (m + 1 == Pf) break;
      const double* add_o = &map.power[static_cast<std::size_t>(wrap_m(m + g.E + 1)) * Nf];
      const double* sub_o = &map.power[static_cast<std::size_t>(wrap_m(m - g.E)) * Nf];
      const double* add_g = &map.power[static_cast<std::size_t>(wrap_m(m + g.Gd + 1)) * Nf];
      const double* sub_g = &map.power[static_cast<std::size_t>(wrap_m(m - g.Gd)) * Nf];
      for (int k = 0; k < K; ++k) {
        so[k] += add_o[k] - sub_o[k];
        sg[k] += add_g[k] - sub_g[k];
      }
    }
    // ... then the prefix sums along range in place: a serial chain per row, so rows go in
    // blocks of kRows interleaved (independent chains) and blocks in parallel; the additions of
    // each row in range order, as one chain would make them.
    constexpr int kRows = 4;
    const std::size_t blocks = (static_cast<std::size_t>(Pf) + kRows - 1) / kRows;
    parallel_for(2 * blocks, o.threads, [&](std::size_t job) {
      double* table = job < blocks ? ws.outer_prefix.data() : ws.guard_prefix.data();
      const int m0 = static_cast<int>((job % blocks) * kRows), rows = std::min(kRows, Pf - m0);
      double* r[kRows];
      for (int j = 0; j < kRows; ++j) r[j] = table + (m0 + std::min(j, rows - 1)) * stride;
      // Running sums in registers (the rows may alias as far as the compiler knows): the same
      // additions, r[k + 1] = r[k] + value, in the same order.
      if (rows == kRows) {
        double sum[kRows];
        for (int j = 0; j < kRows; ++j) sum[j] = r[j][0];
        for (int k = 1; k <= K; ++k)
          for (int j = 0; j < kRows; ++j) r[j][k] = sum[j] += r[j][k];
      } else {
        for (int j = 0; j < rows; ++j) {
          double sum = r[j][0];
          for (int k = 1; k <= K; ++k) r[j][k] = sum += r[j][k];
        }
      }
    });
  }
  // The range bins whose training extents reach R on both sides, [k_lo, k_hi), share one factor.
  const int k_lo = std::min(R, K), k_hi = std::max(k_lo, K - R);
  // A fixed schedule (row m on thread m mod T): each thread's OS scratch is sized in the first
  // call.
  parallel_for_static(static_cast<std::size_t>(Pf), o.threads, [&](std::size_t mi) {
    const int m = static_cast<int>(mi);
    const std::size_t row = static_cast<std::size_t>(m) * Nf;
    const double* power = &map.power[row];
    double* threshold = &res.threshold[row];
    std::uint8_t* detected = &res.detected[row];
    const bool ca = o.kind == CfarKind::kCellAveraging;  // the summed-area rows: CA only
    const double* po = ca ? ws.outer_prefix.data() + mi * (K + 1) : nullptr;
    const double* pg = ca ? ws.guard_prefix.data() + mi * (K + 1) : nullptr;
    thread_local std::vector<double> values, lo, hi;  // OS only: the running thread's, kept
    double guess = 0.0;
    auto test = [&](int k) {  // any bin: its own extents and factor
      const auto [alpha, M] = per_k[k];
      if (M == 0) {
        threshold[k] = 0.0;
        detected[k] = 0;
        return;
      }
      const int a = std::min(R, k), b = std::min(R, K - 1 - k);
      double stat;
      if (ca) {
        const int ga = std::min(g.Gr, a), gb = std::min(g.Gr, b);
        const double s = (po[k + b + 1] - po[k - a]) - (pg[k + gb + 1] - pg[k - ga]);
        stat = std::max(s, 0.0) / M;
      } else {
        values.clear();
        for (int dm = -g.E; dm <= g.E; ++dm) {
          const double* src = &map.power[static_cast<std::size_t>(wrap_m(m + dm)) * Nf];
          for (int dk = -a; dk <= b; ++dk)
            if (std::abs(dk) > g.Gr || std::abs(dm) > g.Gd) values.push_back(src[k + dk]);
        }
        const int rank = std::clamp(static_cast<int>(std::lround(o.os_rank_fraction * M)), 1, M);
        stat = guess = select_kth(values, lo, hi, rank - 1, guess);
      }
      threshold[k] = alpha * stat;
      detected[k] = power[k] > alpha * stat ? 1 : 0;
    };
    for (int k = 0; k < k_lo; ++k) test(k);
    if (ca && k_hi > k_lo && per_k[k_lo].second > 0) {
      // The interior of a CA row: the same arithmetic as test(k) with a = b = R, ga = gb = Gr,
      // without its branches (the loop vectorises; the same bits).
      const double alpha = per_k[k_lo].first, M = per_k[k_lo].second;
      const int Gr = g.Gr;
      for (int k = k_lo; k < k_hi; ++k) {
        const double s = (po[k + R + 1] - po[k - R]) - (pg[k + Gr + 1] - pg[k - Gr]);
        const double t = alpha * (std::max(s, 0.0) / M);
        threshold[k] = t;
        detected[k] = power[k] > t ? 1 : 0;
      }
    } else {
      for (int k = k_lo; k < k_hi; ++k) test(k);
    }
    for (int k = k_hi; k < K; ++k) test(k);
    std::fill(threshold + K, threshold + Nf, 0.0);
    std::fill(detected + K, detected + Nf, 0);
  });

  // Clusters of 8-connected detected cells (Doppler wraps): one peak each.
  std::vector<std::uint8_t>& seen = ws.seen;
  seen.assign(map.power.size(), 0);
  std::vector<std::pair<int, int>>& stack = ws.stack;
  for (int m0 = 0; m0 < Pf; ++m0)
    for (int k0 = 0; k0 < K; ++k0) {
      const std::size_t i0 = static_cast<std::size_t>(m0) * Nf + k0;
      if (k0 % 8 == 0 && k0 + 8 <= K) {  // most cells are not detected: 8 at a time
        std::uint64_t any;
        std::memcpy(&any, &res.detected[i0], sizeof any);
        if (any == 0) {
          k0 += 7;
          continue;
        }
      }
      if (!res.detected[i0] || seen[i0]) continue;
      CfarPeak peak;
      peak.power = -1.0;
      seen[i0] = 1;
      stack.assign(1, {m0, k0});
      while (!stack.empty()) {
        const auto [m, k] = stack.back();
        stack.pop_back();
        const std::size_t i = static_cast<std::size_t>(m) * Nf + k;
        ++peak.cells;
        if (map.power[i] > peak.power) {
          peak.power = map.power[i];
          peak.threshold = res.threshold[i];
          peak.doppler_bin = m;
          peak.range_bin = k;
        }
        for (int dm = -1; dm <= 1; ++dm)
          for (int dk = -1; dk <= 1; ++dk) {
            const int mm = wrap_m(m + dm), kk = k + dk;
            if (kk < 0 || kk >= K) continue;
            const std::size_t j = static_cast<std::size_t>(mm) * Nf + kk;
            if (res.detected[j] && !seen[j]) {
              seen[j] = 1;
              stack.emplace_back(mm, kk);
            }
          }
      }
      const FractionalCell c = interpolate_peak(map, peak.doppler_bin, peak.range_bin);
      peak.doppler_index = c.doppler_index;
      peak.range_index = c.range_index;
      res.peaks.push_back(peak);
    }
  // Strongest first, ties in scan order.
  stable_sort_in_place(res.peaks,
                       [](const CfarPeak& a, const CfarPeak& b) { return a.power > b.power; });
}

}  // namespace fmcwnet::detection
