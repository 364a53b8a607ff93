// Smoothed autocorrelation, EVD + MDL/AIC, MUSIC spectrum (fast == direct), peaks and the map to
// physical units, against independent references and simulated truth.
#include <fmcwnet/detection.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

Waveform small_waveform(int N = 64, int P = 16, int L = 2) {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = N;
  w.chirps_per_frame = P;
  w.rx = L;
  w.sample_rate_hz = N / w.chirp_s;  // keep the sampled ramp = T_sym: 0.75 m bins
  w.required_max_range_m.reset();
  return w;
}

// Snapshot-by-snapshot eq. (16) (normalized by M): the independent reference.
template <typename T>
Eigen::MatrixXcd reference_autocorrelation(const Cube<T>& c, const Subarray& s) {
  const int m = s.size();
  Eigen::MatrixXcd R = Eigen::MatrixXcd::Zero(m, m);
  Eigen::VectorXcd y(m);
  long count = 0;
  for (int l = 0; l + s.L3 <= c.L; ++l)
    for (int p = 0; p + s.L2 <= c.P; ++p)
      for (int n = 0; n + s.L1 <= c.N; ++n, ++count) {
        for (int i3 = 0; i3 < s.L3;
             ++i3)  // eq. (17): y = [M_l; M_{l+1}; ...], M = [m_p; m_{p+1}; ...]
          for (int i2 = 0; i2 < s.L2; ++i2)
            for (int i1 = 0; i1 < s.L1; ++i1)
              y((i3 * s.L2 + i2) * s.L1 + i1) = cd(c(l + i3, p + i2, n + i1));
        R += y * y.adjoint();
      }
  return R / static_cast<double>(count);
}

TEST(Autocorrelation, EqualsSnapshotBySnapshotReference) {
  const Waveform w = small_waveform(40, 12, 3);
  SimulationOptions o;
  o.targets = {point_target(10.0, deg_to_rad(5.0), 2.0, 5.0)};
  const CubeD cube = simulate_frame(w, o).cube;
  const CubeF cubef = cube_cast<float>(cube);
  for (const Subarray s :
       {Subarray{4, 3, 2}, Subarray{5, 1, 1}, Subarray{6, 1, 3}, Subarray{1, 4, 2}}) {
    const Eigen::MatrixXcd ref = reference_autocorrelation(cube, s);
    for (const auto method :
         {AutocorrelationMethod::kStructured, AutocorrelationMethod::kHermitianProduct}) {
      AutocorrelationOptions ao;
      ao.subarray = s;
      ao.method = method;
      ao.threads = 2;
      const AutocorrelationResult r = smoothed_autocorrelation(cube.view(), ao);
      EXPECT_EQ(r.snapshots, static_cast<std::int64_t>(41 - s.L1) * (13 - s.L2) * (4 - s.L3));
      EXPECT_LT((r.R - ref).norm(), 1e-12 * ref.norm());
      ao.threads = 1;  // thread count does not change a bit
      EXPECT_EQ((smoothed_autocorrelation(cube.view(), ao).R - r.R).norm(), 0.0);
      const AutocorrelationResult rf = smoothed_autocorrelation(cubef.view(), ao);
      EXPECT_LT((rf.R - reference_autocorrelation(cubef, s)).norm(),
                1e-5 * ref.norm());  // float products
    }
  }
}

TEST(Autocorrelation, OneDimensionalEq8OnOneChirp) {
  const Waveform w = small_waveform(50, 4, 2);
  SimulationOptions o;
  o.targets = {point_target(12.0, deg_to_rad(0.0), 0.0, 10.0)};
  const CubeD cube = simulate_frame(w, o).cube;
  const CubeView<double> row{&cube(1, 2, 0), 1, 1, cube.N};  // chirp p = 2 on element l = 1
  AutocorrelationOptions ao;
  ao.subarray = {7, 1, 1};
  const Eigen::MatrixXcd R = smoothed_autocorrelation(row, ao).R;
  Eigen::MatrixXcd ref = Eigen::MatrixXcd::Zero(7, 7);
  for (int n = 0; n + 7 <= cube.N; ++n) {  // eq. (8): y_n = [y[n] .. y[n + L1 - 1]]
    Eigen::VectorXcd y(7);
    for (int i = 0; i < 7; ++i) y(i) = cube(1, 2, n + i);
    ref += y * y.adjoint();
  }
  EXPECT_LT((R - ref / (cube.N - 6.0)).norm(), 1e-12 * ref.norm());
}

TEST(Autocorrelation, ForwardBackwardIsHermitianAndPersymmetric) {
  const Waveform w = small_waveform(32, 10, 2);
  SimulationOptions o;
  o.targets = {point_target(8.0, deg_to_rad(12.0), 3.0, 0.0),
               point_target(15.0, deg_to_rad(-8.0), -4.0, 3.0)};
  const CubeD cube = simulate_frame(w, o).cube;
  AutocorrelationOptions ao;
  ao.subarray = {5, 3, 2};
  ao.forward_backward = true;
  const AutocorrelationResult r = smoothed_autocorrelation(cube.view(), ao);
  EXPECT_LT((r.R - r.R.adjoint()).norm(), 1e-14 * r.R.norm());
  const Eigen::MatrixXcd JRJ = r.R.conjugate().reverse();  // J conj(R) J
  EXPECT_LT((r.R - JRJ).norm(), 1e-14 * r.R.norm());
  EXPECT_EQ(r.effective_snapshots, 2.0 * r.snapshots);
  ao.forward_backward = false;
  const Eigen::MatrixXcd F = smoothed_autocorrelation(cube.view(), ao).R;
  EXPECT_GT((F - F.conjugate().reverse()).norm(),
            1e-3 * F.norm());  // forward only: not persymmetric
}

// MDL finds K = 0 on noise and K = 1, 2 at good SNR; AIC (inconsistent: a penalty that does not
// grow with the snapshots) never underestimates there but may overestimate.
TEST(ModelOrder, MdlAndAicCountTargets) {
  const Waveform w = small_waveform(64, 16, 2);
  AutocorrelationOptions ao;
  ao.subarray = {6, 4, 2};
  auto order = [&](const std::vector<Scatterer>& t, std::uint64_t seed, bool fb, OrderRule rule) {
    SimulationOptions o;
    o.targets = t;
    o.seed = seed;
    ao.forward_backward = fb;
    const AutocorrelationResult r = smoothed_autocorrelation(simulate_frame(w, o).cube.view(), ao);
    return model_order(hermitian_eig(r.R).values, r.effective_snapshots, {rule, 1});
  };
  const std::vector<Scatterer> one{point_target(9.0, deg_to_rad(10.0), 4.0, 0.0)};
  const std::vector<Scatterer> two{point_target(9.0, deg_to_rad(10.0), 4.0, 0.0),
                                   point_target(30.0, deg_to_rad(-15.0), -6.0, 3.0)};
  for (std::uint64_t seed = 1; seed <= 5; ++seed)
    for (bool fb : {false, true}) {
      EXPECT_EQ(order({}, seed, fb, OrderRule::kMdl), 0) << seed;
      EXPECT_EQ(order(one, seed, fb, OrderRule::kMdl), 1) << seed;
      EXPECT_EQ(order(two, seed, fb, OrderRule::kMdl), 2) << seed;
      EXPECT_GE(order(two, seed, fb, OrderRule::kAic), 2) << seed;
    }
  Eigen::VectorXd ev(4);
  ev << 10.0, 1.0, 1.0, 1.0;
  EXPECT_EQ(model_order(ev, 100.0, {OrderRule::kFixed, 3}), 3);
  EXPECT_THROW(model_order(ev, 100.0, {OrderRule::kFixed, 4}), InvalidInput);
}

// The leading eigenvectors by inverse iteration: eigenpairs of R to 1e-10, orthonormal, the same
// eigenvalues and signal subspace as the full solver, also for a pair of equal-power targets.
TEST(Subspace, LeadingEigenvectorsByInverseIteration) {
  const Waveform w = small_waveform(64, 16, 2);
  SimulationOptions o;
  o.targets = {point_target(9.0, deg_to_rad(10.0), 4.0, 0.0),
               point_target(30.0, deg_to_rad(-15.0), -6.0, 0.0),
               point_target(20.0, deg_to_rad(3.0), 1.0, -6.0)};
  AutocorrelationOptions ao;
  ao.subarray = {6, 4, 2};
  const Eigen::MatrixXcd R = smoothed_autocorrelation(simulate_frame(w, o).cube.view(), ao).R;
  const HermitianEigensystem e(R);
  const EigenDecomposition full = hermitian_eig(R);
  EXPECT_LT((e.values() - full.values).norm(), 1e-10 * full.values.norm());
  const Eigen::MatrixXcd U = e.leading_vectors(5);
  EXPECT_LT((U.adjoint() * U - Eigen::MatrixXcd::Identity(5, 5)).norm(), 1e-10);
  EXPECT_LT((R * U - U * e.values().head(5).asDiagonal()).norm(), 1e-10 * R.norm());
  const Eigen::MatrixXcd Pi = U.leftCols(3) * U.leftCols(3).adjoint();
  const Eigen::MatrixXcd Pf = full.vectors.leftCols(3) * full.vectors.leftCols(3).adjoint();
  EXPECT_LT((Pi - Pf).norm(), 1e-10);
}

double max_relative_difference(const Spectrum& a, const Spectrum& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    worst = std::max(worst, std::abs(a.values[i] - b.values[i]) / std::abs(b.values[i]));
  return worst;
}

Eigen::MatrixXcd signal_subspace(const CubeD& cube, const Subarray& s, int K) {
  AutocorrelationOptions ao;
  ao.subarray = s;
  return hermitian_eig(smoothed_autocorrelation(cube.view(), ao).R).vectors.leftCols(K);
}

// The pruned-FFT spectrum equals the steering-vector-by-steering-vector reference to 1e-9
// relative, for 1D, 2D and 3D sub-arrays, odd and even grids, centred fast axis.
TEST(MusicSpectrum, FastEqualsDirect) {
  const Waveform w = small_waveform(48, 12, 3);
  SimulationOptions o;
  o.targets = {point_target(9.0, deg_to_rad(10.0), 4.0, 0.0),
               point_target(21.0, deg_to_rad(-12.0), -5.0, 0.0)};
  const CubeD cube = simulate_frame(w, o).cube;
  struct Case {
    Subarray s;
    Grid g;
  };
  const std::vector<Case> cases{
      {{8, 1, 1}, {200, 1, 1}},       // 1D (range)
      {{8, 1, 2}, {64, 1, 16}},       // 2D range-azimuth, eq. (12)
      {{6, 4, 1}, {63, 17, 1}},       // 2D range-Doppler, odd grid
      {{6, 4, 3}, {64, 32, 16}},      // 3D
      {{5, 3, 2}, {40, 9, 7, true}},  // 3D, odd sizes, centred fast axis
      {{4, 2, 2}, {5, 3, 3}},         // grid coarser than the lag span (aliased lags)
  };
  for (const Case& c : cases) {
    const Eigen::MatrixXcd Us = signal_subspace(cube, c.s, 2);
    const Spectrum fast = music_spectrum(Us, c.s, c.g, 2),
                   direct = music_spectrum_direct(Us, c.s, c.g, 2);
    EXPECT_LT(max_relative_difference(fast, direct), 1e-9)
        << c.s.L1 << "x" << c.s.L2 << "x" << c.s.L3;
    EXPECT_EQ(music_spectrum(Us, c.s, c.g, 1).values, fast.values);  // deterministic across threads
  }
}

// Streaming peak search (no stored spectrum) == local maxima of the stored spectrum, any threads.
TEST(MusicSpectrum, StreamingPeaksEqualStoredSpectrumPeaks) {
  const Waveform w = small_waveform(64, 16, 2);
  SimulationOptions o;
  o.targets = {point_target(9.0, deg_to_rad(10.0), 4.0, -3.0),
               point_target(21.0, deg_to_rad(-12.0), -5.0, -3.0),
               point_target(30.0, deg_to_rad(3.0), 1.0, -3.0)};
  const Subarray s{6, 4, 2};
  const Eigen::MatrixXcd Us = signal_subspace(simulate_frame(w, o).cube, s, 3);
  for (const Grid g : {Grid{100, 40, 16}, Grid{37, 9, 5}, Grid{256, 32, 1}}) {
    const Subarray sub = g.W == 1 ? Subarray{6, 4, 1} : s;
    const Eigen::MatrixXcd U = g.W == 1 ? signal_subspace(simulate_frame(w, o).cube, sub, 3) : Us;
    for (int count : {1, 3, 40}) {
      const auto stored = spectrum_peaks(music_spectrum(U, sub, g, 2), U, sub, count);
      for (int threads : {1, 2}) {
        const auto streamed = music_peaks(U, sub, g, count, 0, threads);
        ASSERT_EQ(streamed.size(), stored.size());
        for (std::size_t i = 0; i < stored.size(); ++i) {
          EXPECT_EQ(streamed[i].q, stored[i].q);
          EXPECT_EQ(streamed[i].g, stored[i].g);
          EXPECT_EQ(streamed[i].w, stored[i].w);
        }
      }
      const auto half = music_peaks(U, sub, g, count, g.Q / 2, 2);  // range-limited search
      for (const auto& p : half) EXPECT_LT(p.q, g.Q / 2);
    }
  }
  // Three antennas (L3 = 3: the azimuth rows are scanned, not solved).
  const Waveform w3 = small_waveform(48, 12, 3);
  const Subarray s3{5, 3, 3};
  const Eigen::MatrixXcd U3 = signal_subspace(simulate_frame(w3, o).cube, s3, 3);
  const Grid g3{60, 24, 20};
  const auto stored = spectrum_peaks(music_spectrum(U3, s3, g3, 2), U3, s3, 5);
  const auto streamed = music_peaks(U3, s3, g3, 5, 0, 2);
  ASSERT_EQ(streamed.size(), stored.size());
  for (std::size_t i = 0; i < stored.size(); ++i) {
    EXPECT_EQ(streamed[i].q, stored[i].q);
    EXPECT_EQ(streamed[i].g, stored[i].g);
    EXPECT_EQ(streamed[i].w, stored[i].w);
  }
}

TEST(MusicSpectrum, SignalPowerDerivativesMatchFiniteDifferences) {
  const Waveform w = small_waveform(32, 8, 2);
  SimulationOptions o;
  o.targets = {point_target(9.0, deg_to_rad(10.0), 4.0, 5.0)};
  const Subarray s{5, 3, 2};
  const Eigen::MatrixXcd Us = signal_subspace(simulate_frame(w, o).cube, s, 1);
  const NormalizedTone nu{0.21, 0.13, 0.07};
  const SignalPower f = signal_power(Us, s, nu);
  const double h = 1e-6;
  for (int a = 0; a < 3; ++a) {
    NormalizedTone up = nu, dn = nu;
    double* pu[3] = {&up.fast, &up.slow, &up.spatial};
    double* pd[3] = {&dn.fast, &dn.slow, &dn.spatial};
    *pu[a] += h;
    *pd[a] -= h;
    const SignalPower fu = signal_power(Us, s, up), fd = signal_power(Us, s, dn);
    EXPECT_NEAR(f.gradient(a), (fu.value - fd.value) / (2 * h),
                1e-6 * (1.0 + std::abs(f.gradient(a))));
    for (int b = 0; b < 3; ++b)
      EXPECT_NEAR(f.hessian(a, b), (fu.gradient(b) - fd.gradient(b)) / (2 * h),
                  1e-5 * (1.0 + f.hessian.norm()));
  }
}

// The peak sits at the simulated target and maps back to its range, velocity and azimuth.
TEST(MusicPeaks, PeakAtSimulatedTargetAndPhysicalMap) {
  const Waveform w = small_waveform(128, 32, 2);
  SimulationOptions o;
  const Scatterer t = point_target(37.3, deg_to_rad(14.0), -6.2, 10.0);
  o.targets = {t};
  const CubeD cube = simulate_frame(w, o).cube;
  MusicOptions mo;
  mo.subarray = {16, 8, 2};
  mo.grid = {256, 64, 32};
  const DetectionResult r = detect_music(cube.view(), w, mo);
  ASSERT_EQ(r.model_order, 1);
  ASSERT_EQ(r.detections.size(), 1u);
  const Detection& d = r.detections[0];
  // Within a tenth of the sub-array resolution cells (high SNR, one target).
  const double dr = w.range_resolution_m() * w.samples_per_chirp / mo.subarray.L1;
  const double dv = w.wavelength_m() / (2.0 * mo.subarray.L2 * w.chirp_interval_s);
  EXPECT_NEAR(d.range_m, t.range_m, 0.1 * dr);
  EXPECT_NEAR(d.radial_velocity_mps, t.radial_velocity_mps, 0.1 * dv);
  EXPECT_NEAR(std::sin(d.azimuth_rad), std::sin(t.azimuth_rad),
              0.1 * w.wavelength_m() / (mo.subarray.L3 * w.spacing_m()));
  EXPECT_NEAR(d.power_db, 10.0,
              0.5);  // |a|^2 = SNR (noise power 1), 10 log10 sigma/sqrt(LPN) ~ 0.05 dB

  // Grid -> physical map, eq. (22) corrected: q -> R = (q / Q) f_s c / (2 S), g -> v, w ->
  // sin(phi).
  const Grid& g = mo.grid;
  Waveform separable = w;  // the eq. (22) map itself: no moving-target terms
  separable.model = SignalModel{false, false, false};
  const Detection cell = target_of_tone(separable, g.tone(10, 40, 20));
  EXPECT_NEAR(cell.range_m,
              10.0 / 256 * w.sample_rate_hz * kSpeedOfLight / (2.0 * w.slope_hz_per_s()), 1e-9);
  EXPECT_NEAR(cell.radial_velocity_mps,
              (40.0 - 32.0) / 64 / w.chirp_interval_s * w.wavelength_m() / 2.0, 1e-12);
  EXPECT_NEAR(std::sin(cell.azimuth_rad), (20.0 - 16.0) / 32 * w.wavelength_m() / w.spacing_m(),
              1e-12);
}

// I-only sampling: each target is a mirrored pair (f_b, f_v, sin phi) and its negative; MDL counts
// both, the search keeps the positive beat frequencies and reports the target once, amplitude |a|.
TEST(MusicPeaks, RealSamplingReportsEachTargetOnce) {
  Waveform w = small_waveform(128, 32, 2);
  w.sampling = Sampling::kReal;
  SimulationOptions o;
  const Scatterer t = point_target(20.3, deg_to_rad(-9.0), 5.1, 10.0);
  o.targets = {t};
  MusicOptions mo;
  mo.subarray = {16, 8, 2};
  mo.grid = {256, 64, 32};
  const DetectionResult r = detect_music(simulate_frame(w, o).cube.view(), w, mo);
  EXPECT_EQ(r.model_order, 2);
  ASSERT_EQ(r.detections.size(), 1u);
  const double dr = w.range_resolution_m() * w.samples_per_chirp / mo.subarray.L1;
  const double dv = w.wavelength_m() / (2.0 * mo.subarray.L2 * w.chirp_interval_s);
  EXPECT_NEAR(r.detections[0].range_m, t.range_m, 0.1 * dr);
  EXPECT_NEAR(r.detections[0].radial_velocity_mps, t.radial_velocity_mps, 0.1 * dv);
  EXPECT_NEAR(r.detections[0].power_db, 10.0, 1.0);
}

TEST(MusicPeaks, RejectsBadOptionsNamingTheField) {
  const Waveform w = small_waveform(32, 8, 2);
  const CubeD cube = simulate_frame(w, {}).cube;
  auto message = [&](MusicOptions mo) {
    try {
      detect_music(cube.view(), w, mo);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  MusicOptions mo;
  mo.grid = {64, 16, 8};
  mo.subarray = {33, 4, 2};
  EXPECT_NE(message(mo).find("subarray.L1"), std::string::npos);
  mo.subarray = {8, 4, 3};
  EXPECT_NE(message(mo).find("subarray.L3"), std::string::npos);
  mo.subarray = {8, 4, 2};
  mo.grid.G = 0;
  EXPECT_NE(message(mo).find("grid.G"), std::string::npos);
  mo.grid.G = 16;
  mo.model_order = {OrderRule::kFixed, 64};
  EXPECT_NE(message(mo).find("model_order"), std::string::npos);
  CubeD bad = cube;
  bad(1, 2, 3) = cd(NAN, 0.0);
  mo.model_order = {};
  EXPECT_THROW(detect_music(bad.view(), w, mo), InvalidInput);
}

}  // namespace
}  // namespace fmcwnet::detection
