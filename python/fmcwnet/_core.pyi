# Type stubs of the compiled _core module. Each binding file keeps its own section.
__version__: str

# --- calibration (bind_calibration.cpp) ---
# Network north calibration, Nowak et al. 2019. SI units (m, s, rad); radars are indices 0..n-1
# into the site arrays (the Python layer maps string ids). Azimuths: clockwise from north,
# measured from each radar's own (biased) north; wrapped to (-pi, pi].
import numpy as np
from numpy.typing import NDArray

class CalibrationOptions:
    """Options of the paper's per-epoch method (eqs. (5), (12)-(25), Nowak 2019)."""

    assumed_elevation_rad: float  # eq. (5) for plots without elevation; default 5 deg
    drone_height_m: float  # known drone height in the sites' vertical datum; NaN = use elevation
    min_radars: int  # radars needed in one epoch; default 3, at least 2
    max_gap_s: float  # widest interpolation bracket (eq. 25); NaN = per radar max(gap_periods * median scan period, min_gap_s)
    gap_periods: float  # default 3
    min_gap_s: float  # default 4 s
    max_iterations: int  # Gauss-Newton cap per epoch; default 20
    convergence_m: float  # stop when |dx| and |dy| <= this (the paper's 1 m); default 1.0
    max_hdop: float  # epochs with worse range-only HDOP are skipped (poor geometry); default 10
    min_epochs: int  # fewer epochs for a radar -> warning; default 20
    def __init__(self) -> None: ...

class CalibrationResult:
    """Per-radar corrections plus per-epoch data of one calibration flight."""

    bias_rad: NDArray[np.float64]  # (n,) eq. (12): circular mean of per-epoch errors (NaN: no epochs)
    correction_rad: NDArray[np.float64]  # (n,) eq. (23): -bias
    std_rad: NDArray[np.float64]  # (n,) standard error: circular spread of per-epoch errors / sqrt(m_i)
    radar_epochs: NDArray[np.int64]  # (n,) epochs used per radar
    residual_rms_rad: NDArray[np.float64]  # (n,) RMS of wrap(per-epoch error - bias)
    range_residual_rms_m: NDArray[np.float64]  # (n,) RMS horizontal-range residual at the solutions
    epochs: int  # accepted epochs
    rejected_poor_geometry: int
    rejected_diverged: int  # hit max_iterations, non-finite, or moved farther than possible
    warnings: list[str]
    epoch_time_s: NDArray[np.float64]  # (m,)
    epoch_reference_radar: NDArray[np.int64]  # (m,) the radar whose plot times define the epoch
    epoch_iterations: NDArray[np.int64]  # (m,)
    drone_en_m: NDArray[np.float64]  # (m, 2) estimated drone east/north per epoch (eq. 22)
    epoch_bias_rad: NDArray[np.float64]  # (m, n) per-epoch azimuth errors, NaN where absent

def geodetic_to_enu(
    lat_deg: NDArray[np.float64],
    lon_deg: NDArray[np.float64],
    height_m: NDArray[np.float64],
    origin_index: int = 0,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """WGS84 sites -> (enu_m (n, 3), north_offset_rad (n,)) in the LocalCartesian frame of site
    origin_index. north_offset_rad: azimuth, in the frame, of true north at each site (meridian
    convergence); ValueError on non-finite or out-of-range input."""

def enu_to_geodetic(
    origin_lat_deg: float,
    origin_lon_deg: float,
    origin_height_m: float,
    enu_m: NDArray[np.float64],  # (p, 3) east, north, up in the frame centred on the origin
) -> NDArray[np.float64]:
    """The inverse of geodetic_to_enu: (p, 3) rows lat_deg, lon_deg, height_m (ellipsoidal)."""

def calibrate(
    site_enu_m: NDArray[np.float64],  # (n, 3)
    north_offset_rad: NDArray[np.float64],  # (n,)
    time_s: NDArray[np.float64],  # (p,) any order, radars interleaved
    radar: NDArray[np.int64],  # (p,) index 0..n-1
    range_m: NDArray[np.float64],  # (p,) slant range
    azimuth_rad: NDArray[np.float64],  # (p,) from the radar's own north
    elevation_rad: NDArray[np.float64] | None = None,  # (p,) NaN where not measured
    options: CalibrationOptions | None = None,
    site_height_m: NDArray[np.float64] | None = None,  # (n,) datum of drone_height_m; None = up
) -> CalibrationResult:
    """The paper's method end to end. ValueError naming the field and row (0-based plot index)
    on bad input, fewer than 2 radars, duplicate times of one radar, or no common epochs."""

def apply_corrections(
    azimuth_rad: NDArray[np.float64], radar: NDArray[np.int64], correction_rad: NDArray[np.float64]
) -> NDArray[np.float64]:
    """eq. (24): wrap(azimuth + correction[radar])."""

class Layout:
    """Radar sites (ENU, true north = frame north) and a calibration route."""

    name: str
    radar_ids: list[str]
    site_enu_m: NDArray[np.float64]  # (n, 3)
    waypoints_en_m: NDArray[np.float64]  # (k, 2) polyline, flown in order
    speed_mps: float
    height_m: float  # drone up coordinate (same frame as the sites)
    detection_range_m: float
    def __init__(
        self,
        name: str,
        radar_ids: list[str],
        site_enu_m: NDArray[np.float64],
        waypoints_en_m: NDArray[np.float64],
        speed_mps: float = 10.0,
        height_m: float = 20.0,
        detection_range_m: float = 2500.0,
    ) -> None: ...
    @property
    def route_length_m(self) -> float: ...
    @property
    def duration_s(self) -> float: ...
    def drone_enu_at(self, time_s: NDArray[np.float64]) -> NDArray[np.float64]:
        """(t,) -> (t, 3) drone position on the route."""

def builtin_layout(name: str) -> Layout:
    """'triangle' or 'square' (identical to data/layouts/<name>.json)."""

def builtin_layout_names() -> list[str]: ...
def check_route(
    layout: Layout, step_s: float = 0.1, turn_window_s: float = 5.0
) -> dict[str, float | NDArray[np.float64]]:
    """The paper's route criteria on a layout's route: 'length_m', 'duration_s' and per radar (n,)
    'min_distance_m', 'max_distance_m' (slant), 'min_abs_radial_speed_mps' (outside turn_window_s
    of a turn), 'min_radial_speed_mps' (fastest approach), 'max_radial_speed_mps' (recession)."""

class FlightScenario:
    """One simulated calibration flight: a layout plus per-radar sensor settings."""

    layout: Layout
    scan_rate_hz: NDArray[np.float64]  # (n,)
    sigma_range_m: NDArray[np.float64]  # (n,)
    sigma_azimuth_rad: NDArray[np.float64]  # (n,)
    bias_rad: NDArray[np.float64]  # (n,) constant azimuth error (eq. 3: A_m = A + bias)
    scan_phase_s: NDArray[np.float64]  # (n,) first plot time; NaN = drawn in [0, 1/rate)
    def __init__(
        self,
        layout: Layout,
        scan_rate_hz: NDArray[np.float64],
        sigma_range_m: NDArray[np.float64],
        sigma_azimuth_rad: NDArray[np.float64],
        bias_rad: NDArray[np.float64],
        scan_phase_s: NDArray[np.float64] | None = None,
    ) -> None: ...

def simulate_flight(scenario: FlightScenario, seed: int = 1) -> dict[str, NDArray[np.float64]]:
    """Plots in the real-data format, sorted by time: 'time_s', 'radar' (int64), 'range_m' (slant),
    'azimuth_rad' (own north + bias + noise, wrapped); truth: 'true_range_m', 'true_azimuth_rad',
    'drone_enu_m' (p, 3), 'bias_rad' (n,), 'scan_phase_s' (n,). No plot beyond detection_range_m."""

class MonteCarloResult:
    layout: str
    radar_ids: list[str]
    runs: int
    first_run: int
    seed: int
    elapsed_s: float
    before_rad: NDArray[np.float64]  # (runs, n) constant azimuth error before calibration
    after_rad: NDArray[np.float64]  # (runs, n) bias + correction after calibration (NaN: failed)
    sigma_range_m: NDArray[np.float64]  # (runs, n) drawn per run
    sigma_azimuth_rad: NDArray[np.float64]  # (runs, n)
    scan_rate_hz: NDArray[np.float64]  # (runs, n)
    epochs: NDArray[np.int64]  # (runs,)
    def summary(self) -> list[dict[str, object]]:
        """Per radar: {'before': S, 'after': S, 'worse_fraction': f, 'failed_runs': k}, where S =
        {'mean_rad', 'std_rad', 'best_rad' (min |e|), 'worst_rad' (max |e|), 'above_6deg_fraction'}."""

def montecarlo(
    layout: Layout | str,
    runs: int = 95000,
    seed: int = 1,
    threads: int = 0,
    options: CalibrationOptions | None = None,
    first_run: int = 0,  # runs first_run .. first_run + runs - 1 (chunks concatenate)
) -> MonteCarloResult:
    """Section 3 of the paper: per run and radar, sigma_range from {0.6, 0.8, 1.0, 1.2} m,
    sigma_azimuth from {0.8, 1.0, 1.2, 1.4} deg, scan rate from {2, 1, 1.5, 0.5} Hz, bias uniform
    in +-15 deg, random scan phase; run r uses Rng(seed, r): same numbers on any thread count."""

def montecarlo_summary(
    before_rad: NDArray[np.float64],  # (runs, n), e.g. chunks concatenated in run order
    after_rad: NDArray[np.float64],  # (runs, n); ValueError if the shapes differ
) -> list[dict[str, object]]:
    """MonteCarloResult.summary() of these arrays (the same C++ statistics)."""

# --- calibration batch (bind_calibration_batch.cpp) ---
# Batch maximum-likelihood calibration (issue 4, docs/calibration-batch.md): one robust solve over
# every plot; its Cramer-Rao bound; realistic faults; the fault Monte Carlo (paper vs batch).
# SI units; the frame is the sites' common ENU frame; radars are indices 0..n-1.
from typing import TypedDict

class BatchOptions:
    """Options of the batch solve (C++ BatchOptions, fmcwnet/calibration/batch.hpp)."""

    knot_spacing_s: float  # spline knot spacing; default 1.0
    acceleration_sigma_mps2: float  # motion prior on the knots' acceleration; default 1.0
    acceleration_huber_k: float  # Huber threshold of the motion prior in sigmas (0 = Gaussian); default 2
    max_speed_mps: float  # initialization: speed gate linking epochs into one track; default 30
    estimate_clock_offset: bool  # per-radar clock offsets (relative to radar 0 without a track); default False
    estimate_range_bias: bool  # per-radar range biases; default False
    site_sigma_m: float  # prior std of each reported site's east/north (0.5 = SBAS); 0 = exact (default)
    estimate_height: bool  # one constant drone height (frame up); default True
    drone_height_m: float  # fixed height (estimate_height False) or initial value; NaN = unknown
    assumed_elevation_rad: float  # eq. (5) when estimate_height is False and drone_height_m NaN; default 5 deg
    huber_k: float  # Huber threshold on normalized residuals (0 = least squares); default 3
    gate_sigma: float  # plots beyond this normalized (range, azimuth) distance are rejected; default 5
    track_sigma_m: float  # drone-track prior, east/north; default 2
    track_sigma_up_m: float  # drone-track prior, up; default 4
    warn_probability: float  # chi-square warnings at the 1 - p quantile; default 1e-4
    consistency_segments: int  # time segments per radar of the drift test; default 10
    max_iterations: int  # Gauss-Newton / LM steps per pass; default 50
    max_outer_iterations: int  # noise / gating / motion-weight passes; default 4
    def __init__(self) -> None: ...

class BatchResult:
    """Per-radar estimates (arrays of n) of one batch calibration."""

    bias_rad: NDArray[np.float64]  # measured = true + bias
    correction_rad: NDArray[np.float64]  # eq. (23): -bias
    std_rad: NDArray[np.float64]  # standard error (normal matrix)
    crlb_rad: NDArray[np.float64]  # Cramer-Rao bound at the estimate
    clock_offset_s: NDArray[np.float64]  # true time = radar time + offset (0 when not estimated)
    clock_offset_std_s: NDArray[np.float64]  # NaN when not estimated; 0 for the reference radar 0
    range_bias_m: NDArray[np.float64]  # measured range = true + bias
    range_bias_std_m: NDArray[np.float64]  # NaN when not estimated
    site_offset_m: NDArray[np.float64]  # (n, 2) true - reported site, east/north (0 without site_sigma_m)
    site_offset_std_m: NDArray[np.float64]  # (n, 2) NaN when not estimated
    sigma_range_m: NDArray[np.float64]  # noise used: given or estimated (robust, leverage-corrected)
    sigma_azimuth_rad: NDArray[np.float64]
    sigma_estimated: NDArray[np.bool_]
    plots: NDArray[np.int64]  # input plots per radar
    plots_used: NDArray[np.int64]
    rejected_gate: NDArray[np.int64]  # beyond gate_sigma: false plot / other target / jump
    rejected_outside_track: NDArray[np.int64]  # no friend track at that time
    residual_rms_range_m: NDArray[np.float64]
    residual_rms_azimuth_rad: NDArray[np.float64]
    radar_chi2: NDArray[np.float64]  # normalized residuals of the used plots
    radar_chi2_dof: NDArray[np.float64]
    drift_chi2: NDArray[np.float64]  # segment means (radar moved?); NaN when too few plots
    drift_dof: NDArray[np.int64]
    drone_height_m: float  # NaN in the assumed-elevation mode
    drone_height_std_m: float  # NaN when not estimated
    plot_status: NDArray[np.int64]  # (p,) per input plot: 0 used, 1 gate, 2 outside_track
    clock_reference: int  # radar the clock offsets are relative to; -1 with a drone track / no clocks
    iterations: int
    converged: bool
    settled: bool
    chi2: float
    chi2_dof: float
    warnings: list[str]
    trajectory_t0_s: float
    trajectory_t_end_s: float
    trajectory_knot_spacing_s: float
    trajectory_control_m: NDArray[np.float64]  # (segments + 3, 2) B-spline control points
    def trajectory_at(self, time_s: NDArray[np.float64]) -> NDArray[np.float64]: ...  # (t, 2)

def calibrate_batch(
    site_enu_m: NDArray[np.float64],  # (n, 3)
    north_offset_rad: NDArray[np.float64],  # (n,)
    time_s: NDArray[np.float64],  # (p,)
    radar: NDArray[np.int64],  # (p,)
    range_m: NDArray[np.float64],  # (p,) slant range
    azimuth_rad: NDArray[np.float64],  # (p,) from the radar's own north
    elevation_rad: NDArray[np.float64] | None = None,  # (p,) NaN = not measured
    sigma_range_m: NDArray[np.float64] | None = None,  # (n,) NaN / None = estimated
    sigma_azimuth_rad: NDArray[np.float64] | None = None,  # (n,)
    options: BatchOptions | None = None,
    track_time_s: NDArray[np.float64] | None = None,  # (g,) drone GNSS log, true time
    track_enu_m: NDArray[np.float64] | None = None,  # (g, 3) in the sites' frame
    radar_ids: list[str] | None = None,  # names used in warnings
) -> BatchResult: ...

class CrlbDict(TypedDict):
    bias_rad: NDArray[np.float64]  # (n,)
    clock_offset_s: NDArray[np.float64]  # (n,) NaN where not estimated
    range_bias_m: NDArray[np.float64]  # (n,) NaN where not estimated
    drone_height_m: float  # NaN where not estimated

def crlb(
    site_enu_m: NDArray[np.float64],
    north_offset_rad: NDArray[np.float64],
    sigma_range_m: NDArray[np.float64],  # (n,) required
    sigma_azimuth_rad: NDArray[np.float64],  # (n,) required
    time_s: NDArray[np.float64],  # (p,) plot times, taken as true times
    radar: NDArray[np.int64],  # (p,)
    truth_time_s: NDArray[np.float64],  # (q,) true track
    truth_enu_m: NDArray[np.float64],  # (q, 3); the height is its mean up
    options: BatchOptions | None = None,
    track_time_s: NDArray[np.float64] | None = None,
    track_enu_m: NDArray[np.float64] | None = None,
) -> CrlbDict: ...

class FaultOptions:
    """Realistic faults (C++ FaultOptions, fmcwnet/calibration/faults.hpp)."""

    clock: bool  # clock offsets uniform in +-clock_offset_max_s
    missed: bool  # missed plots (fraction uniform per radar) and track drops
    false_plots: bool  # false plots uniform within the coverage
    height: bool  # drone height uniform in [height_min_m, height_max_m], not told
    site: bool  # reported sites off by N(0, site_sigma_m) per axis
    range_bias: bool  # range bias uniform in +-range_bias_max_m
    clock_offset_max_s: float  # 0.5
    missed_min_fraction: float  # 0.10
    missed_max_fraction: float  # 0.30
    track_drops: int  # 3 per radar and flight
    drop_min_s: float  # 5
    drop_max_s: float  # 20
    false_fraction: float  # 0.02
    height_min_m: float  # 20
    height_max_m: float  # 120
    site_sigma_m: float  # 0.5
    range_bias_max_m: float  # 2
    def __init__(self) -> None: ...
    def any(self) -> bool: ...

def parse_faults(faults: str) -> FaultOptions: ...  # "clock,missed,false,height,site,range-bias" | "realistic" | "none"
def fault_names(faults: FaultOptions) -> str: ...

class FaultedFlightDict(TypedDict):
    time_s: NDArray[np.float64]  # radar time stamps, sorted
    radar: NDArray[np.int64]
    range_m: NDArray[np.float64]
    azimuth_rad: NDArray[np.float64]
    false_plot: NDArray[np.bool_]
    true_time_s: NDArray[np.float64]  # time stamp + clock offset
    site_enu_m: NDArray[np.float64]  # (n, 3) as reported (site errors)
    clock_offset_s: NDArray[np.float64]  # (n,)
    range_bias_m: NDArray[np.float64]  # (n,)
    drone_height_m: float

def apply_faults(
    layout: Layout,
    time_s: NDArray[np.float64],
    radar: NDArray[np.int64],
    range_m: NDArray[np.float64],
    azimuth_rad: NDArray[np.float64],
    drone_enu_m: NDArray[np.float64],  # (p, 3) per clean plot (simulate_flight's drone_enu_m)
    faults: FaultOptions | str = "realistic",
    seed: int = 1,
) -> FaultedFlightDict: ...

class MethodStatsDict(TypedDict):
    mean_rad: float
    std_rad: float
    rmse_rad: float
    p99_rad: float  # 99th percentile of |error|
    worst_rad: float  # max |error|
    worse_fraction: float  # runs with |after| > |before|
    max_worsening_rad: float  # max(|after| - |before|), 0 if never worse
    failed_runs: int

class FaultRadarSummaryDict(TypedDict):
    paper: MethodStatsDict
    batch: MethodStatsDict
    compared_runs: int  # runs in which both methods gave the radar a correction (the stats' runs)
    crlb_rms_rad: float  # over the compared runs with a bound
    rmse_over_crlb: float  # batch RMSE over those same runs / crlb_rms_rad

class FaultMonteCarloResult:
    """Per-run (rows) and per-radar (columns) results of the fault Monte Carlo."""

    layout: str
    radar_ids: list[str]
    faults: str
    runs: int
    first_run: int
    seed: int
    elapsed_s: float
    before_rad: NDArray[np.float64]  # (runs, n) drawn bias
    paper_rad: NDArray[np.float64]  # (runs, n) after the paper's method (NaN: none)
    batch_rad: NDArray[np.float64]  # (runs, n) after the batch solve (NaN: none)
    batch_std_rad: NDArray[np.float64]
    crlb_rad: NDArray[np.float64]  # the batch model's bound at the truth
    sigma_range_m: NDArray[np.float64]
    sigma_azimuth_rad: NDArray[np.float64]
    scan_rate_hz: NDArray[np.float64]
    clock_offset_s: NDArray[np.float64]  # drawn (0 when off)
    range_bias_m: NDArray[np.float64]
    batch_clock_error_s: NDArray[np.float64]  # relative to radar 0; NaN when not estimated
    batch_range_bias_error_m: NDArray[np.float64]
    drone_height_m: NDArray[np.float64]  # (runs,)
    batch_height_m: NDArray[np.float64]
    batch_warnings: NDArray[np.int64]
    batch_rejected: NDArray[np.int64]
    false_plots: NDArray[np.int64]
    false_plots_rejected: NDArray[np.int64]
    def summary(self) -> list[FaultRadarSummaryDict]: ...

def fault_summary(
    before_rad: NDArray[np.float64],  # (runs, n), e.g. chunks concatenated in run order
    paper_rad: NDArray[np.float64],  # (runs, n); ValueError if a shape differs from before_rad's
    batch_rad: NDArray[np.float64],
    crlb_rad: NDArray[np.float64],
) -> list[FaultRadarSummaryDict]:
    """FaultMonteCarloResult.summary() of these arrays (the same C++ statistics)."""

def fault_montecarlo(
    layout: Layout | str,
    runs: int = 1000,
    seed: int = 1,
    threads: int = 0,
    faults: FaultOptions | str = "realistic",
    batch_options: BatchOptions | None = None,
    calibration_options: CalibrationOptions | None = None,
    first_run: int = 0,
    fit_fault_unknowns: bool = True,
    batch_knows_noise: bool = False,
    compute_crlb: bool = True,
) -> FaultMonteCarloResult: ...

# --- detection (bind_detection.cpp) ---
# Choi 2018 MUSIC engine and the frame simulator. SI units; cubes are numpy (L, P, N) arrays
# [rx antenna][chirp][fast-time sample], complex64 or complex128, C-contiguous, finite. Beat model
# (conventions.md): y = a exp(j 2 pi (f_b n T_s + f_v p T_PRI + (d/lambda) sin(phi) l)), f_b = 2 S R / c,
# f_v = 2 v / lambda; azimuth positive toward element 0; receding = positive velocity.
# Sub-arrays are (L1, L2, L3) = (fast time, chirps, antennas); grids (Q, G, W) the same axes.
# Bad input raises ValueError naming the field. Heavy calls release the GIL.

class SignalModel:
    range_doppler_coupling: bool  # the Doppler adds to the beat frequency (motion within a chirp)
    range_migration: bool  # the range follows R_0 + v t over the frame
    instantaneous_frequency: bool  # Doppler and array phases at f_0 + S (t_n - tau), not carrier_hz
    def __init__(
        self,
        range_doppler_coupling: bool = True,
        range_migration: bool = True,
        instantaneous_frequency: bool = True,
    ) -> None: ...

class Waveform:
    carrier_hz: float  # f_0, the start of the sweep
    bandwidth_hz: float
    chirp_s: float  # T_sym, sampled part of the ramp
    chirp_interval_s: float  # T_PRI
    sample_rate_hz: float
    samples_per_chirp: int  # N
    chirps_per_frame: int  # P
    rx: int  # L
    element_spacing_m: float  # d; 0 = one wavelength
    sampling: str  # "complex" (I + jQ) or "real" (I only: beat up to f_s / 2)
    stated_field_of_view_rad: float | None  # validate() rejects a spacing that folds it
    required_max_range_m: float | None  # validate() rejects a sample rate that cannot hold it
    model: SignalModel  # the beat-signal model of the data (default: the full physics)
    def __init__(
        self,
        carrier_hz: float = 24.025e9,
        bandwidth_hz: float = 200e6,
        chirp_s: float = 204.8e-6,
        chirp_interval_s: float = 250e-6,
        sample_rate_hz: float = 12.5e6,
        samples_per_chirp: int = 2560,
        chirps_per_frame: int = 64,
        rx: int = 2,
        element_spacing_m: float = 0.0,
        sampling: str = "complex",
        stated_field_of_view_rad: float | None = None,
        required_max_range_m: float | None = None,
        model: SignalModel = ...,
    ) -> None: ...
    @property
    def slope_hz_per_s(self) -> float: ...  # S = B / T_sym
    @property
    def wavelength_m(self) -> float: ...
    @property
    def spacing_m(self) -> float: ...  # d actually used
    @property
    def sample_period_s(self) -> float: ...
    @property
    def sampled_bandwidth_hz(self) -> float: ...
    @property
    def range_resolution_m(self) -> float: ...  # c / (2 B_sampled)
    @property
    def max_range_m(self) -> float: ...
    @property
    def velocity_resolution_mps(self) -> float: ...
    @property
    def max_velocity_mps(self) -> float: ...  # +- lambda / (4 T_PRI)
    @property
    def field_of_view_rad(self) -> float: ...  # +- asin(lambda / (2 d))
    @property
    def frame_duration_s(self) -> float: ...  # P T_PRI
    def validate(self) -> None:
        """ValueError naming the field when the combination is not a valid radar."""

def choi2018_waveform() -> Waveform:
    """The paper's radar: 24.025 GHz + 200 MHz, 12.5 MHz ADC, N = 2560, P = 64, T_PRI = 250 us,
    two elements spaced lambda (+-30 deg), 1.5 km required (docs/detection.md)."""

class Scatterer:
    range_m: float
    azimuth_rad: float
    radial_velocity_mps: float
    snr_db: float  # per sample per element, against SimulationOptions.noise_power
    amplitude: float | None  # linear beat amplitude; overrides snr_db
    phase_rad: float | None  # None: seeded uniform draw
    def __init__(
        self,
        range_m: float = 100.0,
        azimuth_rad: float = 0.0,
        radial_velocity_mps: float = 0.0,
        snr_db: float = 20.0,
        amplitude: float | None = None,
        phase_rad: float | None = None,
    ) -> None: ...

class SimulationOptions:
    # list fields return copies: assign a whole new list (options.targets = [...]), not .append
    targets: list[Scatterer]
    clutter: list[Scatterer]  # stationary: radial_velocity_mps must be 0
    leakage_snr_db: float | None  # Tx->Rx leakage near zero range, zero Doppler
    leakage_range_m: float
    leakage_drift_hz: float  # slow phase drift of the leakage over the frame (0 = stationary)
    noise_power: float  # E|w|^2 per complex sample
    noise: bool
    adc_bits: int  # 0 = off; 12 = the paper's ADC
    adc_full_scale: float  # 0 = the frame's peak |I|, |Q|
    seed: int
    def __init__(
        self,
        targets: list[Scatterer] = ...,
        clutter: list[Scatterer] = ...,
        leakage_snr_db: float | None = None,
        leakage_range_m: float = 0.3,
        leakage_drift_hz: float = 0.0,
        noise_power: float = 1.0,
        noise: bool = True,
        adc_bits: int = 0,
        adc_full_scale: float = 0.0,
        seed: int = 1,
    ) -> None: ...

class SimulationResult:
    cube: NDArray[np.complex128]  # (L, P, N)
    target_amplitudes: NDArray[np.complex128]  # beat amplitude a_k of each target
    clutter_amplitudes: NDArray[np.complex128]
    noise_power: float

def simulate_frame(waveform: Waveform, options: SimulationOptions) -> SimulationResult: ...

class MusicOptions:
    subarray: tuple[int, int, int]  # (L1, L2, L3)
    grid: tuple[int, int, int]  # (Q, G, W)
    model_order: str | int  # "mdl" (Wax-Kailath, the paper's), "aic" or a fixed K >= 1
    clutter: str  # "none" | "mean" | "subspace" (section 6.1)
    forward_backward: bool
    mode: str  # "paper" (the published method) | "zoom" (coarse FFT cells, zoomed MUSIC, NLS)
    threads: int  # 0 = all cores
    def __init__(
        self,
        subarray: tuple[int, int, int] = (8, 8, 2),
        grid: tuple[int, int, int] = (512, 128, 64),
        model_order: str | int = "mdl",
        clutter: str = "none",
        forward_backward: bool = False,
        mode: str = "paper",
        threads: int = 0,
    ) -> None: ...

class AutocorrelationResult:
    matrix: NDArray[np.complex128]  # (L1 L2 L3, L1 L2 L3), index (i3 L2 + i2) L1 + i1
    snapshots: int  # M = (N-L1+1)(P-L2+1)(L-L3+1)
    effective_snapshots: float  # used by MDL/AIC (2M with forward-backward)

def autocorrelation(
    cube: NDArray[np.complex64] | NDArray[np.complex128],
    subarray: tuple[int, int, int] = (8, 8, 2),
    forward_backward: bool = False,
    threads: int = 0,
    method: str = "structured",
) -> AutocorrelationResult:
    """Smoothed 3D autocorrelation, eqs. (16)-(17), normalized by M; L2 = L3 = 1 gives eq. (8) and
    L2 = 1 eq. (12) (each summed over the chirps/elements the cube holds). method "structured"
    (block-Hankel face updates, the fast default) or "hermitian_product" (R = Y Y^H by blocks):
    the same matrix."""

def model_order(eigenvalues: NDArray[np.float64], snapshots: float, rule: str = "mdl") -> int:
    """MDL or AIC (Wax-Kailath 1985) on eigenvalues in any order."""

class MusicSpectrum:
    values: NDArray[np.float64]  # (Q, G, W) pseudo-spectrum, eq. (20) corrected
    model_order: int
    eigenvalues: NDArray[np.float64]  # of R, descending
    range_m: NDArray[np.float64]  # (Q,) range of each q
    radial_velocity_mps: NDArray[np.float64]  # (G,) velocity of each g (centred: g - G/2)
    azimuth_rad: NDArray[np.float64]  # (W,) azimuth of each w (centred; NaN outside +-90 deg)
    def range_doppler(self) -> NDArray[np.float64]:
        """(Q, G) max over azimuth (like Figs 17a-19a)."""
    def range_azimuth(self) -> NDArray[np.float64]:
        """(Q, W) max over Doppler (like Figs 17b-19b)."""

def music_spectrum(
    cube: NDArray[np.complex64] | NDArray[np.complex128],
    waveform: Waveform,
    options: MusicOptions = ...,
    method: str = "fast",
) -> MusicSpectrum:
    """Paper-mode 3D pseudo-spectrum on the whole band after the options' clutter mitigation;
    method "direct" evaluates it steering vector by steering vector (reference, slow)."""

class Detection:
    range_m: float
    azimuth_rad: float
    radial_velocity_mps: float
    power_db: float
    @property
    def azimuth_deg(self) -> float: ...
    def __init__(
        self, range_m: float = 0.0, azimuth_rad: float = 0.0, radial_velocity_mps: float = 0.0, power_db: float = 0.0
    ) -> None: ...

class DetectionResult:
    model_order: int
    detections: list[Detection]  # strongest first
    def __init__(self) -> None: ...
    def to_dict(self) -> dict[str, object]:
        """{"model_order": K, "detections": [{"range_m", "azimuth_deg", "radial_velocity_mps", "power_db"}]}"""

def detect_music(
    cube: NDArray[np.complex64] | NDArray[np.complex128], waveform: Waveform, options: MusicOptions = ...
) -> DetectionResult:
    """The paper's pipeline (mode "paper"); mode "zoom" runs the zoomed chain (detect_zoom)."""

# --- detection fft (bind_detection_fft.cpp) ---
# The conventional chain beside MUSIC, the Cramer-Rao bound, the full-data likelihood refinement
# and the zoom mode (docs/detection-accuracy.md). Cubes as in the detection section. Map rows are
# Doppler (centred: row P_fft/2 is zero velocity), columns range (f_b = k f_s / N_fft).
from typing import overload

class RangeDopplerOptions:
    range_window: str  # "hann" | "hamming" | "blackman" | "rectangular" ("none")
    doppler_window: str
    range_padding: int  # range FFT length = padding * N, 1..64
    doppler_padding: int  # Doppler FFT length = padding * P
    remove_chirp_mean: bool  # stationary clutter: subtract the mean over chirps (section 6.1)
    def __init__(
        self,
        range_window: str = "hann",
        doppler_window: str = "hann",
        range_padding: int = 1,
        doppler_padding: int = 1,
        remove_chirp_mean: bool = False,
    ) -> None: ...

class CfarOptions:
    kind: str  # "ca" (cell averaging) | "os" (ordered statistic)
    guard_range: int  # cells each side of the cell under test
    guard_doppler: int
    train_range: int  # training cells beyond the guard, each side
    train_doppler: int
    pfa: float  # false-alarm probability per cell; threshold factors derived analytically
    os_rank_fraction: float  # OS: k = round(fraction * M)
    threads: int  # 0 = all cores
    def __init__(
        self,
        kind: str = "ca",
        guard_range: int = 2,
        guard_doppler: int = 2,
        train_range: int = 8,
        train_doppler: int = 4,
        pfa: float = 1e-6,
        os_rank_fraction: float = 0.75,
        threads: int = 0,
    ) -> None: ...

class FftOptions:
    map: RangeDopplerOptions
    cfar: CfarOptions
    max_detections: int  # 0 = every CFAR cluster
    def __init__(
        self,
        map: RangeDopplerOptions = ...,
        cfar: CfarOptions = ...,
        max_detections: int = 0,
    ) -> None: ...

class RangeDopplerMap:
    elements: int  # L
    doppler_bins: int  # P_fft
    range_bins: int  # N_fft
    valid_range_bins: int  # N_fft (complex sampling) or N_fft / 2 (real)
    coherent_gain: float  # |spectrum| of a unit-amplitude tone on a bin centre
    noise_gain: float  # E|spectrum|^2 per unit noise power per element
    @property
    def power(self) -> NDArray[np.float64]: ...  # (P_fft, N_fft) sum over elements of |spectrum|^2
    @property
    def spectrum(self) -> NDArray[np.complex128]: ...  # (L, P_fft, N_fft)
    def range_m(self, waveform: Waveform) -> NDArray[np.float64]:
        """(N_fft,) range of each column (no coupling)."""
    def radial_velocity_mps(self, waveform: Waveform) -> NDArray[np.float64]:
        """(P_fft,) radial velocity of each row."""

def range_doppler_map(
    cube: NDArray[np.complex64] | NDArray[np.complex128], waveform: Waveform, options: RangeDopplerOptions = ...
) -> RangeDopplerMap: ...

class CfarPeak:
    doppler_bin: int  # strongest cell of the cluster
    range_bin: int
    doppler_index: float  # off-grid peak, map bins (Jacobsen / log-parabola)
    range_index: float
    power: float
    threshold: float
    cells: int  # cells in the cluster

def cfar(map: RangeDopplerMap, options: CfarOptions = ...) -> dict[str, object]:
    """{'detected': bool (P_fft, N_fft), 'threshold': float (P_fft, N_fft), 'peaks': list[CfarPeak]}."""

def detect_fft(
    cube: NDArray[np.complex64] | NDArray[np.complex128], waveform: Waveform, options: FftOptions = ...
) -> DetectionResult:
    """Range-Doppler map, CFAR, clusters, off-grid peaks, phase-comparison azimuth; power_db =
    10 log10 |a|^2 from the peak cell (scalloping not corrected)."""

class CrbResult:
    range_m: float  # standard deviations; inf on an axis with one sample
    velocity_mps: float
    azimuth_rad: float
    @property
    def azimuth_deg(self) -> float: ...

def crb(waveform: Waveform, target: Detection, snr_db: float) -> CrbResult:
    """Cramer-Rao bound of one target at the frame start under waveform.model (deterministic
    amplitude and phase, white noise); snr_db per sample and element, |a|^2 / noise power (the
    simulator's snr_db)."""

class RefineOptions:
    max_sweeps: int  # RELAX cycles over the targets
    newton_iterations: int
    tolerance_bins: float  # converged when no frequency moves more (FFT bins)
    remove_chirp_mean: bool  # fit the mean-removed (clutter-mitigated) model
    merge_bins: float  # fits closer than this on every axis are one target
    min_snr_db: float  # drop fits below this integrated SNR |a|^2 ||u||^2 / noise
    threads: int  # 0 = all cores
    def __init__(
        self,
        max_sweeps: int = 50,
        newton_iterations: int = 20,
        tolerance_bins: float = 1e-6,
        remove_chirp_mean: bool = False,
        merge_bins: float = 0.25,
        min_snr_db: float = 13.0,
        threads: int = 1,
    ) -> None: ...

class RefineResult:
    detections: list[Detection]  # strongest first; power_db = 10 log10 |a|^2
    noise_power: float  # from the final residual
    sweeps: int
    @property
    def amplitudes(self) -> NDArray[np.complex128]: ...  # (K,) a at (l, p, n) = (0, 0, 0)
    @property
    def tones(self) -> NDArray[np.float64]: ...  # (K, 3) cycles per sample, chirp, element
    @property
    def snr_db(self) -> NDArray[np.float64]: ...  # (K,) integrated SNR of each fit

@overload
def refine(
    cube: NDArray[np.complex64] | NDArray[np.complex128],
    waveform: Waveform,
    initial: list[Detection],
    options: RefineOptions = ...,
) -> RefineResult: ...
@overload
def refine(
    cube: NDArray[np.complex64] | NDArray[np.complex128],
    waveform: Waveform,
    initial: DetectionResult,
    options: RefineOptions = ...,
) -> RefineResult: ...

class ZoomOptions:
    coarse: FftOptions  # coarse range-Doppler CFAR
    music: MusicOptions  # window estimator (sub-array, grid over the window, order, FB); clutter on the frame
    range_decimation: int  # 0 = automatic (ZoomOptions.plan)
    doppler_decimation: int
    snapshot_ratio: float  # automatic: effective snapshots >= ratio * L1 L2 L3
    stopband_db: float  # Kaiser low-pass, 21..150
    max_cells: int  # strongest CFAR clusters zoomed
    max_peaks_per_cell: int
    refine: RefineOptions
    def __init__(self) -> None: ...
    def plan(self, waveform: Waveform) -> dict[str, int]:
        """{'range_decimation', 'range_taps', 'range_samples', 'doppler_decimation', 'doppler_taps',
        'doppler_chirps'} of the windows for this waveform."""

@overload
def detect_zoom(
    cube: NDArray[np.complex64] | NDArray[np.complex128], waveform: Waveform, options: ZoomOptions = ...
) -> DetectionResult: ...
@overload
def detect_zoom(
    cube: NDArray[np.complex64] | NDArray[np.complex128], waveform: Waveform, options: MusicOptions
) -> DetectionResult: ...
