"""
fmcwnet C++ core (Eigen, FFTW, GeographicLib). Use the fmcwnet package, not this module.
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AutocorrelationResult', 'BatchOptions', 'BatchResult', 'CalibrationOptions', 'CalibrationResult', 'CfarOptions', 'CfarPeak', 'CrbResult', 'Detection', 'DetectionResult', 'Detector', 'FaultMonteCarloResult', 'FaultOptions', 'FftOptions', 'FlightScenario', 'Layout', 'MAX_PLOTS', 'MEMORY_BUDGET_BYTES', 'MonteCarloResult', 'MusicOptions', 'MusicSpectrum', 'RadarCalibration', 'RangeDopplerMap', 'RangeDopplerOptions', 'RefineOptions', 'RefineResult', 'Scatterer', 'SignalModel', 'SimulationOptions', 'SimulationResult', 'TrackReport', 'Tracker', 'TrackerOptions', 'Waveform', 'ZoomOptions', 'apply_corrections', 'apply_faults', 'autocorrelation', 'batch_crb', 'builtin_layout', 'builtin_layout_names', 'calibrate', 'calibrate_batch', 'cfar', 'check_cube', 'check_plots', 'check_route', 'check_sites', 'check_study', 'choi2018_waveform', 'crb', 'doppler_hz', 'enu_to_geodetic', 'fault_montecarlo', 'fault_names', 'fault_summary', 'geodetic_to_enu', 'model_order', 'montecarlo', 'montecarlo_summary', 'music_spectrum', 'paper_sensor_sets', 'parse_faults', 'range_doppler_map', 'refine', 'require_plots', 'run_settings', 'simulate_flight', 'simulate_frame', 'simulate_run', 'solve_assignment', 'wrap_angle']
class CalibrationOptions:
    """
    Options of the paper's per-epoch method (Nowak 2019).
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self, radars: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        The options' own checks for a network of `radars`: fmcwnet.InputError (source 'options', field).
        """
    @property
    def assumed_elevation_rad(self) -> float:
        ...
    @assumed_elevation_rad.setter
    def assumed_elevation_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def convergence_m(self) -> float:
        ...
    @convergence_m.setter
    def convergence_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drone_height_m(self) -> float:
        ...
    @drone_height_m.setter
    def drone_height_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gap_periods(self) -> float:
        ...
    @gap_periods.setter
    def gap_periods(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_gap_s(self) -> float:
        ...
    @max_gap_s.setter
    def max_gap_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_hdop(self) -> float:
        ...
    @max_hdop.setter
    def max_hdop(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_epochs(self) -> int:
        ...
    @min_epochs.setter
    def min_epochs(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_gap_s(self) -> float:
        ...
    @min_gap_s.setter
    def min_gap_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_radars(self) -> int:
        ...
    @min_radars.setter
    def min_radars(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class RadarCalibration:
    """
    One radar's answer of either method (CalibrationResult.radars, BatchResult.radars); the fields the other method does not fill keep their defaults (NaN, 0).
    """
    def __repr__(self) -> str:
        ...
    @property
    def bias_rad(self) -> float:
        ...
    @property
    def clock_offset_s(self) -> float:
        ...
    @property
    def clock_offset_std_s(self) -> float:
        ...
    @property
    def correction_rad(self) -> float:
        ...
    @property
    def crb_rad(self) -> float:
        ...
    @property
    def drift_chi2(self) -> float:
        ...
    @property
    def drift_dof(self) -> int:
        ...
    @property
    def epochs_used(self) -> int:
        ...
    @property
    def max_radial_speed_mps(self) -> float:
        ...
    @property
    def min_radial_speed_mps(self) -> float:
        ...
    @property
    def plots(self) -> int:
        ...
    @property
    def plots_used(self) -> int:
        ...
    @property
    def range_bias_m(self) -> float:
        ...
    @property
    def range_bias_std_m(self) -> float:
        ...
    @property
    def rejected_gate(self) -> int:
        ...
    @property
    def rejected_outside_track(self) -> int:
        ...
    @property
    def residual_chi2(self) -> float:
        ...
    @property
    def residual_chi2_dof(self) -> float:
        ...
    @property
    def residual_rms_azimuth_rad(self) -> float:
        ...
    @property
    def residual_rms_range_m(self) -> float:
        ...
    @property
    def sigma_azimuth_rad(self) -> float:
        ...
    @property
    def sigma_estimated(self) -> bool:
        ...
    @property
    def sigma_range_m(self) -> float:
        ...
    @property
    def site_offset_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def site_offset_std_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def std_rad(self) -> float:
        ...
class CalibrationResult:
    """
    Per-radar corrections and per-epoch data of one flight.
    """
    def radar_columns(self) -> dict:
        """
        The fields of `radars` this method fills, as {name: array over the radars}.
        """
    @property
    def drone_en_m(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def epoch_bias_rad(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def epoch_iterations(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def epoch_reference_radar(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def epoch_time_s(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def epochs(self) -> int:
        ...
    @property
    def radars(self) -> list[RadarCalibration]:
        ...
    @property
    def rejected_diverged(self) -> int:
        ...
    @property
    def rejected_poor_geometry(self) -> int:
        ...
    @property
    def warnings(self) -> list[str]:
        ...
class Layout:
    """
    Radar sites (ENU) and a calibration route.
    """
    def __init__(self, name: str, radar_ids: collections.abc.Sequence[str], site_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], waypoints_en_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]", "flags.c_contiguous"], speed_mps: typing.SupportsFloat | typing.SupportsIndex = 10.0, height_m: typing.SupportsFloat | typing.SupportsIndex = 20.0, detection_range_m: typing.SupportsFloat | typing.SupportsIndex = 2500.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def drone_enu_at(self, time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        """
        (t,) -> (t, 3) drone position on the route (clamped to it).
        """
    @property
    def detection_range_m(self) -> float:
        ...
    @property
    def duration_s(self) -> float:
        ...
    @property
    def height_m(self) -> float:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def radar_ids(self) -> list[str]:
        ...
    @property
    def route_length_m(self) -> float:
        ...
    @property
    def site_enu_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
        ...
    @property
    def speed_mps(self) -> float:
        ...
    @property
    def waypoints_en_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
        ...
class FlightScenario:
    """
    A layout plus per-radar sensor settings of one flight.
    """
    def __init__(self, layout: Layout, scan_rate_hz: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], sigma_range_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], sigma_azimuth_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], bias_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], scan_phase_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> None:
        ...
    @property
    def bias_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def layout(self) -> Layout:
        ...
    @property
    def scan_phase_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def scan_rate_hz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sigma_azimuth_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def sigma_range_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
class MonteCarloResult:
    """
    Per-run errors of the Monte Carlo.
    """
    def summary(self) -> list:
        """
        Per radar: before/after mean, std, best (min |e|), worst (max |e|), fraction above 6 deg; the fraction of runs where the radar got worse.
        """
    @property
    def after_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def before_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def elapsed_s(self) -> float:
        ...
    @property
    def epochs(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def first_run(self) -> int:
        ...
    @property
    def layout(self) -> str:
        ...
    @property
    def radar_ids(self) -> list[str]:
        ...
    @property
    def runs(self) -> int:
        ...
    @property
    def scan_rate_hz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def sigma_azimuth_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def sigma_range_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class BatchOptions:
    """
    Options of the batch maximum-likelihood calibration.
    """
    estimate_clock_offset: bool
    estimate_height: bool
    estimate_range_bias: bool
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        The options' own checks: fmcwnet.InputError (source 'options', field).
        """
    @property
    def acceleration_huber_k(self) -> float:
        ...
    @acceleration_huber_k.setter
    def acceleration_huber_k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def acceleration_sigma_mps2(self) -> float:
        ...
    @acceleration_sigma_mps2.setter
    def acceleration_sigma_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def assumed_elevation_rad(self) -> float:
        ...
    @assumed_elevation_rad.setter
    def assumed_elevation_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def consistency_segments(self) -> int:
        ...
    @consistency_segments.setter
    def consistency_segments(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def drone_height_m(self) -> float:
        ...
    @drone_height_m.setter
    def drone_height_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_sigma(self) -> float:
        ...
    @gate_sigma.setter
    def gate_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def huber_k(self) -> float:
        ...
    @huber_k.setter
    def huber_k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def knot_spacing_s(self) -> float:
        ...
    @knot_spacing_s.setter
    def knot_spacing_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_iterations(self) -> int:
        ...
    @max_iterations.setter
    def max_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_outer_iterations(self) -> int:
        ...
    @max_outer_iterations.setter
    def max_outer_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_speed_mps(self) -> float:
        ...
    @max_speed_mps.setter
    def max_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def separation_radial_speed_mps(self) -> float:
        ...
    @separation_radial_speed_mps.setter
    def separation_radial_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def site_sigma_m(self) -> float:
        ...
    @site_sigma_m.setter
    def site_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def track_sigma_m(self) -> float:
        ...
    @track_sigma_m.setter
    def track_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def track_sigma_up_m(self) -> float:
        ...
    @track_sigma_up_m.setter
    def track_sigma_up_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def warn_probability(self) -> float:
        ...
    @warn_probability.setter
    def warn_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class FaultOptions:
    """
    Realistic faults for the Monte Carlo.
    """
    clock: bool
    false_plots: bool
    height: bool
    missed: bool
    range_bias: bool
    site: bool
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def any(self) -> bool:
        ...
    @property
    def clock_offset_max_s(self) -> float:
        ...
    @clock_offset_max_s.setter
    def clock_offset_max_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drop_max_s(self) -> float:
        ...
    @drop_max_s.setter
    def drop_max_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drop_min_s(self) -> float:
        ...
    @drop_min_s.setter
    def drop_min_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def false_fraction(self) -> float:
        ...
    @false_fraction.setter
    def false_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_max_m(self) -> float:
        ...
    @height_max_m.setter
    def height_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def height_min_m(self) -> float:
        ...
    @height_min_m.setter
    def height_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def missed_max_fraction(self) -> float:
        ...
    @missed_max_fraction.setter
    def missed_max_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def missed_min_fraction(self) -> float:
        ...
    @missed_min_fraction.setter
    def missed_min_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_bias_max_m(self) -> float:
        ...
    @range_bias_max_m.setter
    def range_bias_max_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def site_sigma_m(self) -> float:
        ...
    @site_sigma_m.setter
    def site_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def track_drops(self) -> int:
        ...
    @track_drops.setter
    def track_drops(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class BatchResult:
    """
    Per-radar estimates of one batch calibration.
    """
    def radar_columns(self) -> dict:
        """
        The fields of `radars` this method fills, as {name: array over the radars}.
        """
    def trajectory_at(self, time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
        """
        (t,) -> (t, 2) fitted drone east/north (frame time axis: radar 0's clock, or true time with a drone track).
        """
    @property
    def chi2(self) -> float:
        ...
    @property
    def chi2_dof(self) -> float:
        ...
    @property
    def clock_reference(self) -> int:
        ...
    @property
    def converged(self) -> bool:
        ...
    @property
    def drone_height_m(self) -> float:
        ...
    @property
    def drone_height_std_m(self) -> float:
        ...
    @property
    def iterations(self) -> int:
        ...
    @property
    def plot_status(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def radars(self) -> list[RadarCalibration]:
        ...
    @property
    def settled(self) -> bool:
        ...
    @property
    def trajectory_control_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 2]"]:
        ...
    @property
    def trajectory_knot_spacing_s(self) -> float:
        ...
    @property
    def trajectory_t0_s(self) -> float:
        ...
    @property
    def trajectory_t_end_s(self) -> float:
        ...
    @property
    def warnings(self) -> list[str]:
        ...
class FaultMonteCarloResult:
    """
    Per-run errors of the paper's method and the batch solve.
    """
    def summary(self) -> list:
        """
        Per radar, for 'paper' and 'batch': mean, std, rmse, p99 (99th percentile of |error|), worst, worse_fraction, max_worsening_rad, failed_runs; and the batch RMSE over the RMS bound.
        """
    @property
    def batch_clock_error_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def batch_height_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def batch_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def batch_range_bias_error_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def batch_rejected(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def batch_std_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def batch_warnings(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def before_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def clock_offset_s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def crb_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def drone_height_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def elapsed_s(self) -> float:
        ...
    @property
    def false_plots(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def false_plots_rejected(self) -> typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"]:
        ...
    @property
    def faults(self) -> str:
        ...
    @property
    def first_run(self) -> int:
        ...
    @property
    def layout(self) -> str:
        ...
    @property
    def paper_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def radar_ids(self) -> list[str]:
        ...
    @property
    def range_bias_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def runs(self) -> int:
        ...
    @property
    def scan_rate_hz(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def sigma_azimuth_rad(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
    @property
    def sigma_range_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        ...
class SignalModel:
    """
    Terms of the exact de-chirped phase the data hold (tone_map.hpp); all on by default, off only for data already compensated for a term.
    """
    __hash__: typing.ClassVar[None] = None
    instantaneous_frequency: bool
    range_doppler_coupling: bool
    range_migration: bool
    def __eq__(self, arg0: SignalModel) -> bool:
        ...
    def __init__(self, range_doppler_coupling: bool = True, range_migration: bool = True, instantaneous_frequency: bool = True) -> None:
        ...
    def __repr__(self) -> str:
        ...
class Waveform:
    """
    FMCW waveform and receive array (Choi 2018, section 2). SI units.
    """
    model: SignalModel
    sampling: str
    def __init__(self, carrier_hz: typing.SupportsFloat | typing.SupportsIndex = 24025000000.0, bandwidth_hz: typing.SupportsFloat | typing.SupportsIndex = 200000000.0, chirp_s: typing.SupportsFloat | typing.SupportsIndex = 0.0002048, chirp_interval_s: typing.SupportsFloat | typing.SupportsIndex = 0.00025, sample_rate_hz: typing.SupportsFloat | typing.SupportsIndex = 12500000.0, samples_per_chirp: typing.SupportsInt | typing.SupportsIndex = 2560, chirps_per_frame: typing.SupportsInt | typing.SupportsIndex = 64, rx: typing.SupportsInt | typing.SupportsIndex = 2, element_spacing_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, sampling: str = 'complex', stated_field_of_view_rad: typing.SupportsFloat | typing.SupportsIndex | None = None, required_max_range_m: typing.SupportsFloat | typing.SupportsIndex | None = None, model: SignalModel = ..., tx: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def validate(self) -> None:
        """
        ValueError naming the field when the combination is not a valid radar.
        """
    @property
    def bandwidth_hz(self) -> float:
        ...
    @bandwidth_hz.setter
    def bandwidth_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def carrier_hz(self) -> float:
        ...
    @carrier_hz.setter
    def carrier_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def chirp_interval_s(self) -> float:
        ...
    @chirp_interval_s.setter
    def chirp_interval_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def chirp_s(self) -> float:
        ...
    @chirp_s.setter
    def chirp_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def chirps_per_frame(self) -> int:
        ...
    @chirps_per_frame.setter
    def chirps_per_frame(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def element_spacing_m(self) -> float:
        ...
    @element_spacing_m.setter
    def element_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def elements(self) -> int:
        ...
    @property
    def field_of_view_rad(self) -> float:
        ...
    @property
    def frame_duration_s(self) -> float:
        ...
    @property
    def max_range_m(self) -> float:
        ...
    @property
    def max_velocity_mps(self) -> float:
        ...
    @property
    def range_resolution_m(self) -> float:
        ...
    @property
    def required_max_range_m(self) -> float | None:
        ...
    @required_max_range_m.setter
    def required_max_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def rx(self) -> int:
        ...
    @rx.setter
    def rx(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_period_s(self) -> float:
        ...
    @property
    def sample_rate_hz(self) -> float:
        ...
    @sample_rate_hz.setter
    def sample_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sampled_bandwidth_hz(self) -> float:
        ...
    @property
    def samples_per_chirp(self) -> int:
        ...
    @samples_per_chirp.setter
    def samples_per_chirp(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def slope_hz_per_s(self) -> float:
        ...
    @property
    def slot_s(self) -> float:
        ...
    @property
    def spacing_m(self) -> float:
        ...
    @property
    def stated_field_of_view_rad(self) -> float | None:
        ...
    @stated_field_of_view_rad.setter
    def stated_field_of_view_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def tx(self) -> int:
        ...
    @tx.setter
    def tx(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_resolution_mps(self) -> float:
        ...
    @property
    def wavelength_m(self) -> float:
        ...
class Scatterer:
    """
    One point scatterer of the frame simulator (SI units).
    """
    def __init__(self, range_m: typing.SupportsFloat | typing.SupportsIndex = 100.0, azimuth_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0, radial_velocity_mps: typing.SupportsFloat | typing.SupportsIndex = 0.0, snr_db: typing.SupportsFloat | typing.SupportsIndex = 20.0, amplitude: typing.SupportsFloat | typing.SupportsIndex | None = None, phase_rad: typing.SupportsFloat | typing.SupportsIndex | None = None) -> None:
        ...
    @property
    def amplitude(self) -> float | None:
        ...
    @amplitude.setter
    def amplitude(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def azimuth_rad(self) -> float:
        ...
    @azimuth_rad.setter
    def azimuth_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def phase_rad(self) -> float | None:
        ...
    @phase_rad.setter
    def phase_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def radial_velocity_mps(self) -> float:
        ...
    @radial_velocity_mps.setter
    def radial_velocity_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_m(self) -> float:
        ...
    @range_m.setter
    def range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def snr_db(self) -> float:
        ...
    @snr_db.setter
    def snr_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimulationOptions:
    """
    Frame simulator settings (simulation.hpp).
    """
    noise: bool
    def __init__(self, targets: collections.abc.Sequence[Scatterer] = [], clutter: collections.abc.Sequence[Scatterer] = [], leakage_snr_db: typing.SupportsFloat | typing.SupportsIndex | None = None, leakage_range_m: typing.SupportsFloat | typing.SupportsIndex = 0.3, leakage_drift_hz: typing.SupportsFloat | typing.SupportsIndex = 0.0, noise_power: typing.SupportsFloat | typing.SupportsIndex = 1.0, noise: bool = True, adc_bits: typing.SupportsInt | typing.SupportsIndex = 0, adc_full_scale: typing.SupportsFloat | typing.SupportsIndex = 0.0, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
    @property
    def adc_bits(self) -> int:
        ...
    @adc_bits.setter
    def adc_bits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def adc_full_scale(self) -> float:
        ...
    @adc_full_scale.setter
    def adc_full_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def clutter(self) -> list[Scatterer]:
        ...
    @clutter.setter
    def clutter(self, arg0: collections.abc.Sequence[Scatterer]) -> None:
        ...
    @property
    def leakage_drift_hz(self) -> float:
        ...
    @leakage_drift_hz.setter
    def leakage_drift_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def leakage_range_m(self) -> float:
        ...
    @leakage_range_m.setter
    def leakage_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def leakage_snr_db(self) -> float | None:
        ...
    @leakage_snr_db.setter
    def leakage_snr_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex | None) -> None:
        ...
    @property
    def noise_power(self) -> float:
        ...
    @noise_power.setter
    def noise_power(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def targets(self) -> list[Scatterer]:
        ...
    @targets.setter
    def targets(self, arg0: collections.abc.Sequence[Scatterer]) -> None:
        ...
class SimulationResult:
    @property
    def clutter_amplitudes(self) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    @property
    def cube(self) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    @property
    def noise_power(self) -> float:
        ...
    @property
    def target_amplitudes(self) -> numpy.typing.NDArray[numpy.complex128]:
        ...
class MusicOptions:
    """
    The paper's MUSIC estimator settings (music.hpp).
    """
    clutter: str
    forward_backward: bool
    model_order: typing.Any
    def __init__(self, subarray: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (8, 8, 2), grid: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (512, 128, 64), model_order: typing.Any = 'mdl', clutter: str = 'none', forward_backward: bool = False, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def grid(self) -> tuple[int, int, int]:
        ...
    @grid.setter
    def grid(self, arg1: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def subarray(self) -> tuple[int, int, int]:
        ...
    @subarray.setter
    def subarray(self, arg1: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def threads(self) -> int:
        ...
    @threads.setter
    def threads(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class AutocorrelationResult:
    @property
    def effective_snapshots(self) -> float:
        ...
    @property
    def matrix(self) -> typing.Annotated[numpy.typing.NDArray[numpy.complex128], "[m, n]"]:
        ...
    @property
    def snapshots(self) -> int:
        ...
class MusicSpectrum:
    """
    Paper-mode 3D pseudo-spectrum on the (Q, G, W) grid.
    """
    def range_azimuth(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (Q, W) max over Doppler (like Figs 17b-19b).
        """
    def range_doppler(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (Q, G) max over azimuth (like Figs 17a-19a).
        """
    @property
    def azimuth_rad(self) -> list[float]:
        ...
    @property
    def eigenvalues(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        ...
    @property
    def model_order(self) -> int:
        ...
    @property
    def radial_velocity_mps(self) -> list[float]:
        ...
    @property
    def range_m(self) -> list[float]:
        ...
    @property
    def values(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class Detection:
    """
    One detected target (SI; azimuth positive toward element 0).
    """
    def __init__(self, range_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, azimuth_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0, radial_velocity_mps: typing.SupportsFloat | typing.SupportsIndex = 0.0, power_db: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def azimuth_deg(self) -> float:
        ...
    @property
    def azimuth_rad(self) -> float:
        ...
    @azimuth_rad.setter
    def azimuth_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def power_db(self) -> float:
        ...
    @power_db.setter
    def power_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def radial_velocity_mps(self) -> float:
        ...
    @radial_velocity_mps.setter
    def radial_velocity_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_m(self) -> float:
        ...
    @range_m.setter
    def range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class DetectionResult:
    def __init__(self) -> None:
        ...
    def to_dict(self) -> dict:
        ...
    @property
    def detections(self) -> list[Detection]:
        ...
    @detections.setter
    def detections(self, arg0: collections.abc.Sequence[Detection]) -> None:
        ...
    @property
    def extended_fits(self) -> int:
        ...
    @extended_fits.setter
    def extended_fits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def model_order(self) -> int:
        ...
    @model_order.setter
    def model_order(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def objects(self) -> int:
        ...
    @objects.setter
    def objects(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def windows_dropped(self) -> int:
        ...
    @windows_dropped.setter
    def windows_dropped(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class RangeDopplerOptions:
    """
    Windowed, zero-padded range and Doppler FFTs, summed over the elements.
    """
    doppler_window: str
    range_window: str
    remove_chirp_mean: bool
    def __init__(self, range_window: str = 'hann', doppler_window: str = 'hann', range_padding: typing.SupportsInt | typing.SupportsIndex = 1, doppler_padding: typing.SupportsInt | typing.SupportsIndex = 1, remove_chirp_mean: bool = False) -> None:
        ...
    @property
    def doppler_padding(self) -> int:
        ...
    @doppler_padding.setter
    def doppler_padding(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def range_padding(self) -> int:
        ...
    @range_padding.setter
    def range_padding(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class CfarOptions:
    """
    2D CA-/OS-CFAR on the range-Doppler map (Doppler wraps).
    """
    kind: str
    def __init__(self, kind: str = 'ca', guard_range: typing.SupportsInt | typing.SupportsIndex = 2, guard_doppler: typing.SupportsInt | typing.SupportsIndex = 2, train_range: typing.SupportsInt | typing.SupportsIndex = 8, train_doppler: typing.SupportsInt | typing.SupportsIndex = 4, pfa: typing.SupportsFloat | typing.SupportsIndex = 1e-06, os_rank_fraction: typing.SupportsFloat | typing.SupportsIndex = 0.75, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def guard_doppler(self) -> int:
        ...
    @guard_doppler.setter
    def guard_doppler(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def guard_range(self) -> int:
        ...
    @guard_range.setter
    def guard_range(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def os_rank_fraction(self) -> float:
        ...
    @os_rank_fraction.setter
    def os_rank_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pfa(self) -> float:
        ...
    @pfa.setter
    def pfa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        ...
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def train_doppler(self) -> int:
        ...
    @train_doppler.setter
    def train_doppler(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def train_range(self) -> int:
        ...
    @train_range.setter
    def train_range(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class FftOptions:
    """
    The conventional chain: range-Doppler map, CFAR, phase comparison.
    """
    cfar: CfarOptions
    map: RangeDopplerOptions
    def __init__(self, map: RangeDopplerOptions = ..., cfar: CfarOptions = ..., max_detections: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @property
    def max_detections(self) -> int:
        ...
    @max_detections.setter
    def max_detections(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class RangeDopplerMap:
    """
    Range-Doppler spectra per element and the summed power map.
    """
    def radial_velocity_mps(self, waveform: Waveform) -> numpy.typing.NDArray[numpy.float64]:
        """
        (P_fft,) radial velocity of each row (centred: row P_fft/2 is 0).
        """
    def range_m(self, waveform: Waveform) -> numpy.typing.NDArray[numpy.float64]:
        """
        (N_fft,) range of each column, f_b = 2 S R / c (no coupling).
        """
    @property
    def coherent_gain(self) -> float:
        ...
    @property
    def doppler_bins(self) -> int:
        ...
    @property
    def elements(self) -> int:
        ...
    @property
    def noise_gain(self) -> float:
        ...
    @property
    def power(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def range_bins(self) -> int:
        ...
    @property
    def spectrum(self) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    @property
    def valid_range_bins(self) -> int:
        ...
class CfarPeak:
    @property
    def cells(self) -> int:
        ...
    @property
    def doppler_bin(self) -> int:
        ...
    @property
    def doppler_index(self) -> float:
        ...
    @property
    def power(self) -> float:
        ...
    @property
    def range_bin(self) -> int:
        ...
    @property
    def range_index(self) -> float:
        ...
    @property
    def threshold(self) -> float:
        ...
class CrbResult:
    """
    Cramer-Rao standard deviations (inf on an axis with one sample).
    """
    @property
    def azimuth_deg(self) -> float:
        ...
    @property
    def azimuth_rad(self) -> float:
        ...
    @property
    def range_m(self) -> float:
        ...
    @property
    def velocity_mps(self) -> float:
        ...
class RefineOptions:
    """
    Full-data likelihood refinement (Newton + cyclic RELAX).
    """
    remove_chirp_mean: bool
    def __init__(self, max_sweeps: typing.SupportsInt | typing.SupportsIndex = 50, newton_iterations: typing.SupportsInt | typing.SupportsIndex = 20, tolerance_bins: typing.SupportsFloat | typing.SupportsIndex = 1e-06, remove_chirp_mean: bool = False, merge_bins: typing.SupportsFloat | typing.SupportsIndex = 0.25, min_snr_db: typing.SupportsFloat | typing.SupportsIndex = 13.0, threads: typing.SupportsInt | typing.SupportsIndex = 1, max_joint_group: typing.SupportsInt | typing.SupportsIndex = 3, extended_sweeps: typing.SupportsInt | typing.SupportsIndex = 2) -> None:
        ...
    @property
    def extended_sweeps(self) -> int:
        ...
    @extended_sweeps.setter
    def extended_sweeps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_joint_group(self) -> int:
        ...
    @max_joint_group.setter
    def max_joint_group(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_sweeps(self) -> int:
        ...
    @max_sweeps.setter
    def max_sweeps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def merge_bins(self) -> float:
        ...
    @merge_bins.setter
    def merge_bins(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_snr_db(self) -> float:
        ...
    @min_snr_db.setter
    def min_snr_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def newton_iterations(self) -> int:
        ...
    @newton_iterations.setter
    def newton_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def threads(self) -> int:
        ...
    @threads.setter
    def threads(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def tolerance_bins(self) -> float:
        ...
    @tolerance_bins.setter
    def tolerance_bins(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RefineResult:
    @property
    def amplitudes(self) -> numpy.typing.NDArray[numpy.complex128]:
        ...
    @property
    def detections(self) -> list[Detection]:
        ...
    @property
    def extended_fits(self) -> int:
        ...
    @property
    def noise_power(self) -> float:
        ...
    @property
    def snr_db(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def sweeps(self) -> int:
        ...
    @property
    def tones(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class ZoomOptions:
    """
    Zoom method settings (zoom.hpp); the windows' estimator is a MusicOptions and the coarse stage an FftOptions (Detector).
    """
    refine: RefineOptions
    def __init__(self) -> None:
        ...
    def plan(self, waveform: Waveform, estimator: MusicOptions = ...) -> dict:
        """
        The window decimations chosen for this waveform (plan_zoom).
        """
    @property
    def doppler_decimation(self) -> int:
        ...
    @doppler_decimation.setter
    def doppler_decimation(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def grid(self) -> tuple[int, int, int]:
        """
        The windows' MUSIC grid (Q, G, W); MusicOptions.grid is the paper's whole band.
        """
    @grid.setter
    def grid(self, arg1: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def max_model_order(self) -> int:
        ...
    @max_model_order.setter
    def max_model_order(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_peaks_per_window(self) -> int:
        ...
    @max_peaks_per_window.setter
    def max_peaks_per_window(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_windows(self) -> int:
        ...
    @max_windows.setter
    def max_windows(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def range_decimation(self) -> int:
        ...
    @range_decimation.setter
    def range_decimation(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def snapshot_ratio(self) -> float:
        ...
    @snapshot_ratio.setter
    def snapshot_ratio(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stopband_db(self) -> float:
        ...
    @stopband_db.setter
    def stopband_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackerOptions:
    """
    Per-radar tracker settings (tracker.hpp, docs/tracking.md); validated on construction and by validate().
    """
    def __init__(self, **kwargs) -> None:
        """
        TrackerOptions(**fields): defaults for every field not given.
        """
    def is_valid(self) -> bool:
        ...
    def validate(self) -> None:
        """
        Raise ValueError naming the first bad field.
        """
    @property
    def azimuth_acceleration_sigma_radps2(self) -> float:
        ...
    @azimuth_acceleration_sigma_radps2.setter
    def azimuth_acceleration_sigma_radps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def azimuth_sigma_rad(self) -> float:
        ...
    @azimuth_sigma_rad.setter
    def azimuth_sigma_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def confirm_hits(self) -> int:
        ...
    @confirm_hits.setter
    def confirm_hits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def confirm_window(self) -> int:
        ...
    @confirm_window.setter
    def confirm_window(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_chi2(self) -> float:
        ...
    @gate_chi2.setter
    def gate_chi2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def initial_azimuth_rate_sigma_radps(self) -> float:
        ...
    @initial_azimuth_rate_sigma_radps.setter
    def initial_azimuth_rate_sigma_radps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_misses(self) -> int:
        ...
    @max_misses.setter
    def max_misses(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_tracks(self) -> int:
        ...
    @max_tracks.setter
    def max_tracks(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def radial_velocity_sigma_mps(self) -> float:
        ...
    @radial_velocity_sigma_mps.setter
    def radial_velocity_sigma_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_acceleration_sigma_mps2(self) -> float:
        ...
    @range_acceleration_sigma_mps2.setter
    def range_acceleration_sigma_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_sigma_m(self) -> float:
        ...
    @range_sigma_m.setter
    def range_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackReport:
    """
    One live track after a frame's update (tracker.hpp).
    """
    @property
    def azimuth_rad(self) -> float:
        ...
    @property
    def azimuth_rate_radps(self) -> float:
        ...
    @property
    def azimuth_sigma_rad(self) -> float:
        ...
    @property
    def confirmed(self) -> bool:
        ...
    @property
    def detection(self) -> int:
        ...
    @property
    def hits(self) -> int:
        ...
    @property
    def misses(self) -> int:
        ...
    @property
    def power_db(self) -> float:
        ...
    @property
    def radial_velocity_mps(self) -> float:
        ...
    @property
    def radial_velocity_sigma_mps(self) -> float:
        ...
    @property
    def range_m(self) -> float:
        ...
    @property
    def range_sigma_m(self) -> float:
        ...
    @property
    def track_id(self) -> int:
        ...
    @property
    def updated(self) -> bool:
        ...
class Tracker:
    """
    Per-radar tracker: CV Kalman filters, gating, GNN, M-of-N (tracker.hpp). Not thread-safe: one per radar.
    """
    def __init__(self, options: TrackerOptions = ...) -> None:
        ...
    def reset(self) -> None:
        ...
    def update(self, time_s: typing.SupportsFloat | typing.SupportsIndex, detections: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 4]", "flags.c_contiguous"]) -> list[TrackReport]:
        """
        One frame: detections (n, 4) [range_m, azimuth_rad, radial_velocity_mps, power_db]; returns every live track (TrackReport list).
        """
    @property
    def confirmed_count(self) -> int:
        ...
    @property
    def frames(self) -> int:
        ...
    @property
    def options(self) -> TrackerOptions:
        ...
class Detector:
    """
    Streaming detector (detector.hpp): validated and planned once, then process(cube) per frame. One frame at a time per Detector.
    """
    def __init__(self, waveform: Waveform, method: str = 'zoom', estimator: MusicOptions = ..., fft: FftOptions = ..., zoom: ZoomOptions = ..., threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def process(self, cube: typing.Any) -> DetectionResult:
        """
        Detections of one frame: complex64 / complex128 (L, P, N) or int16 (L, P, N, 2).
        """
    @property
    def method(self) -> str:
        ...
    @property
    def threads(self) -> int:
        ...
    @property
    def waveform(self) -> Waveform:
        ...
def apply_corrections(azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], correction_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    eq. (24): wrap(azimuth + correction[radar]).
    """
def apply_faults(layout: Layout, time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], range_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], drone_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], faults: FaultOptions | str = 'realistic', seed: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
    """
    The realistic faults applied to a clean simulated flight (simulate_flight's arrays), drawn from Rng(seed): the faulted plots sorted by radar time stamp plus the drawn truth.
    """
def autocorrelation(cube: typing.Any, subarray: tuple[typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex, typing.SupportsInt | typing.SupportsIndex] = (8, 8, 2), forward_backward: bool = False, threads: typing.SupportsInt | typing.SupportsIndex = 0, method: str = 'structured') -> AutocorrelationResult:
    """
    Smoothed 3D autocorrelation, eqs. (16)-(17) normalized by M (autocorrelation.hpp).
    """
def batch_crb(site_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], north_offset_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], sigma_range_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], sigma_azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], truth_time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], truth_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], options: BatchOptions | None = None, track_time_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, track_enu_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"] | None = None) -> dict:
    """
    Cramer-Rao lower bounds (standard deviations) of the batch model for plots at the given (true) times and radars along the true track: {'bias_rad', 'clock_offset_s', 'range_bias_m' (NaN where not estimated), 'drone_height_m'}.
    """
def builtin_layout(name: str) -> Layout:
    """
    'triangle' or 'square' (identical to data/layouts/<name>.json).
    """
def builtin_layout_names() -> list[str]:
    ...
def calibrate(site_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], north_offset_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], range_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], elevation_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, options: CalibrationOptions | None = None, site_height_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, radar_ids: collections.abc.Sequence[str] | None = None) -> CalibrationResult:
    """
    The paper's method end to end (eqs. (5), (12)-(25), Nowak 2019). fmcwnet.InputError (source, 0-based index, field) on bad input or when no common epoch exists.
    """
def calibrate_batch(site_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], north_offset_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], range_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], elevation_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, sigma_range_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, sigma_azimuth_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, options: BatchOptions | None = None, track_time_s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, track_enu_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 3]"] | None = None, radar_ids: collections.abc.Sequence[str] | None = None) -> BatchResult:
    """
    One robust maximum-likelihood solve over every plot (spline trajectory, per-radar biases, optional clock offsets / range biases / drone height). sigma_* NaN = estimated from the residuals. A drone track (true time, frame ENU) is a prior on the trajectory. ValueError naming the field on bad input.
    """
def cfar(map: RangeDopplerMap, options: CfarOptions = ...) -> dict:
    """
    CFAR on a RangeDopplerMap: {'detected': bool (P_fft, N_fft), 'threshold': (P_fft, N_fft) (0 outside the valid range bins), 'peaks': [CfarPeak] one per cluster, strongest first}.
    """
def check_cube(cube: typing.Any, waveform: Waveform | None = None) -> None:
    """
    The detectors' cube rule (range_doppler.hpp check_cube): a complex64/complex128 (L, P, N) array of finite samples, with the waveform's shape when one is given; fmcwnet.InputError.
    """
def check_plots(sites: typing.SupportsInt | typing.SupportsIndex, time_s: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], radar: typing.Annotated[numpy.typing.NDArray[numpy.int64], "[m, 1]"], range_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], azimuth_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], elevation_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None) -> None:
    """
    The plots' checks of both calibration methods (fmcwnet/calibration/checks.hpp); fmcwnet.InputError (source 'plots', 0-based index, field).
    """
def check_route(layout: Layout, step_s: typing.SupportsFloat | typing.SupportsIndex = 0.1, turn_window_s: typing.SupportsFloat | typing.SupportsIndex = 5.0) -> dict:
    """
    The paper's route criteria measured on a layout's route (per-radar arrays).
    """
def check_sites(site_enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"], north_offset_rad: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], sigma_range_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, sigma_azimuth_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"] | None = None, radar_ids: collections.abc.Sequence[str] | None = None) -> None:
    """
    The sites' checks of both calibration methods (fmcwnet/calibration/checks.hpp); fmcwnet.InputError (source 'sites', 0-based index, field).
    """
def check_study(layout: Layout | str, runs: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
    """
    The core's checks of a whole study's counts (every chunk together: the runs' memory budget, threads), before any work; InputError naming the field.
    """
def choi2018_waveform() -> Waveform:
    """
    The paper's radar preset (docs/detection.md).
    """
def crb(waveform: Waveform, target: Detection, snr_db: typing.SupportsFloat | typing.SupportsIndex) -> CrbResult:
    """
    CRB of one target's range, radial velocity and azimuth at the frame start under waveform.model; snr_db per sample and element (|a|^2 / noise).
    """
def doppler_hz(waveform: Waveform, radial_velocity_mps: typing.SupportsFloat | typing.SupportsIndex, range_m: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    The motion model's Doppler frequency 2 v f_D / c (f_D: the mean instantaneous frequency of the echo under waveform.model); a slot started dt later (TDM-MIMO) sees the phase advanced by 2 pi doppler_hz dt.
    """
def enu_to_geodetic(origin_lat_deg: typing.SupportsFloat | typing.SupportsIndex, origin_lon_deg: typing.SupportsFloat | typing.SupportsIndex, origin_height_m: typing.SupportsFloat | typing.SupportsIndex, enu_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]", "flags.c_contiguous"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"]:
    """
    The inverse of geodetic_to_enu: (p, 3) ENU points of the frame centred on the origin -> (p, 3) rows lat_deg, lon_deg, height_m (GeographicLib LocalCartesian::Reverse).
    """
def fault_montecarlo(layout: Layout | str, runs: typing.SupportsInt | typing.SupportsIndex = 1000, seed: typing.SupportsInt | typing.SupportsIndex = 1, threads: typing.SupportsInt | typing.SupportsIndex = 0, faults: FaultOptions | str = 'realistic', batch_options: BatchOptions | None = None, calibration_options: CalibrationOptions | None = None, first_run: typing.SupportsInt | typing.SupportsIndex = 0, fit_fault_unknowns: bool = True, batch_knows_noise: bool = False, compute_crb: bool = True) -> FaultMonteCarloResult:
    """
    The paper's section 3 study with faults, solved by the paper's method and the batch solve on the same runs (runs first_run .. first_run + runs - 1; chunks concatenate to the same numbers).
    """
def fault_names(faults: FaultOptions) -> str:
    """
    The enabled faults, comma-separated ('none').
    """
def fault_summary(before_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], paper_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], batch_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], crb_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> list:
    """
    FaultMonteCarloResult.summary() of per-run arrays (runs, n), e.g. chunks of one study concatenated in run order: the same C++ statistics.
    """
def geodetic_to_enu(lat_deg: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], lon_deg: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], height_m: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], origin_index: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
    """
    WGS84 sites -> (enu_m (n, 3), north_offset_rad (n,)) around site origin_index (GeographicLib LocalCartesian; north_offset_rad = meridian convergence).
    """
def model_order(eigenvalues: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, 1]"], snapshots: typing.SupportsFloat | typing.SupportsIndex, rule: str = 'mdl') -> int:
    """
    MDL or AIC (Wax-Kailath 1985).
    """
def montecarlo(layout: Layout | str, runs: typing.SupportsInt | typing.SupportsIndex = 95000, seed: typing.SupportsInt | typing.SupportsIndex = 1, threads: typing.SupportsInt | typing.SupportsIndex = 0, options: CalibrationOptions | None = None, first_run: typing.SupportsInt | typing.SupportsIndex = 0) -> MonteCarloResult:
    """
    Section 3 of the paper on a layout (or a built-in layout's name): runs first_run .. first_run + runs - 1, run r uses Rng(seed, r), so the numbers depend neither on the thread count nor on how a study is split into chunks.
    """
def montecarlo_summary(before_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], after_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"]) -> list:
    """
    MonteCarloResult.summary() of per-run arrays (runs, n), e.g. chunks of one study concatenated in run order: the same C++ statistics.
    """
def music_spectrum(cube: typing.Any, waveform: Waveform, options: MusicOptions = ..., method: str = 'fast') -> MusicSpectrum:
    """
    Paper-mode pseudo-spectrum (after the options' clutter mitigation); 'direct' is the slow reference.
    """
def paper_sensor_sets() -> dict:
    """
    The sets the Monte Carlo draws each radar's settings from (Nowak 2019, section 3, points 2e-2h), and the bias limit: {sigma_range_set_m, sigma_azimuth_set_rad, scan_rate_set_hz, max_bias_rad}.
    """
def parse_faults(faults: str) -> FaultOptions:
    """
    'clock,missed,false,height,site,range-bias' (any subset), 'realistic' (all) or 'none'. ValueError naming an unknown fault.
    """
def range_doppler_map(cube: typing.Any, waveform: Waveform, options: RangeDopplerOptions = ...) -> RangeDopplerMap:
    """
    Windowed range and Doppler FFTs of an (L, P, N) cube; power = sum over elements (for plots and CFAR).
    """
@typing.overload
def refine(cube: typing.Any, waveform: Waveform, initial: collections.abc.Sequence[Detection], options: RefineOptions = ...) -> RefineResult:
    """
    Maximizes the full-data likelihood of every initial target jointly (cyclic RELAX of 3D periodograms).
    """
@typing.overload
def refine(cube: typing.Any, waveform: Waveform, initial: DetectionResult, options: RefineOptions = ...) -> RefineResult:
    ...
def require_plots(duration_s: typing.SupportsFloat | typing.SupportsIndex, total_rate_hz: typing.SupportsFloat | typing.SupportsIndex, source: str = 'options', field: str = 'scan_rate_hz') -> None:
    """
    fmcwnet.InputError unless the flight's plots fit the core's budget (MAX_PLOTS).
    """
def run_settings(layout: Layout | str, run: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> FlightScenario:
    """
    Run `run`'s sensor settings of montecarlo(layout, seed=seed): Rng(seed, run), the paper's sets (scan phases NaN: drawn by the simulator).
    """
def simulate_flight(scenario: FlightScenario, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
    """
    Plots in the real-data format, sorted by time, plus the truth (see _core.pyi).
    """
def simulate_frame(waveform: Waveform, options: SimulationOptions) -> SimulationResult:
    """
    One frame of beat samples, (L, P, N) complex128 (seeded).
    """
def simulate_run(scenario: FlightScenario, run: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 1) -> dict:
    """
    Run `run` of montecarlo(seed=seed) as a flight (same dict as simulate_flight): with the scenario of run_settings(layout, run, seed) exactly the plots that run solves.
    """
def solve_assignment(cost: typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]", "flags.f_contiguous"]) -> list[int]:
    """
    Minimum-cost assignment (Hungarian): per row the column or -1.
    """
def wrap_angle(a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    Angle(s) in radians wrapped to (-pi, pi] (the one wrap of docs/conventions.md): a float for a float, else an array.
    """
MAX_PLOTS: float = 10000000.0
MEMORY_BUDGET_BYTES: float = 4294967296.0
__version__: str = '0.1.0'
