#pragma once
// The field tables of the calibration results (struct_dict.hpp): each radar's answer of both
// methods, the Monte Carlo summaries of both studies and the route check. One table per struct,
// here only.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <cstdint>
#include <tuple>
#include <type_traits>
#include <vector>

#include "fmcwnet/calibration/faults_montecarlo.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"
#include "fmcwnet/calibration/types.hpp"
#include "struct_dict.hpp"

namespace fmcwnet::python {

// Each radar's answer (RadarCalibration, both methods): the fields both methods fill, the paper's
// own, the batch solve's own. Bound once (bind_calibration.cpp: def_readonly on RadarCalibration)
// and as per-radar columns of each method's result (radar_columns()).
inline auto common_radar_fields() {
  using S = calibration::RadarCalibration;
  return std::make_tuple(field("bias_rad", &S::bias_rad),
                         field("correction_rad", &S::correction_rad), field("std_rad", &S::std_rad),
                         field("residual_rms_azimuth_rad", &S::residual_rms_azimuth_rad),
                         field("residual_rms_range_m", &S::residual_rms_range_m));
}
inline auto paper_only_radar_fields() {
  using S = calibration::RadarCalibration;
  return std::make_tuple(field("epochs_used", &S::epochs_used));
}
inline auto batch_only_radar_fields() {
  using S = calibration::RadarCalibration;
  return std::make_tuple(
      field("crb_rad", &S::crb_rad), field("clock_offset_s", &S::clock_offset_s),
      field("clock_offset_std_s", &S::clock_offset_std_s), field("range_bias_m", &S::range_bias_m),
      field("range_bias_std_m", &S::range_bias_std_m), field("site_offset_m", &S::site_offset_m),
      field("site_offset_std_m", &S::site_offset_std_m), field("sigma_range_m", &S::sigma_range_m),
      field("sigma_azimuth_rad", &S::sigma_azimuth_rad),
      field("sigma_estimated", &S::sigma_estimated), field("plots", &S::plots),
      field("plots_used", &S::plots_used), field("rejected_gate", &S::rejected_gate),
      field("rejected_outside_track", &S::rejected_outside_track),
      field("residual_chi2", &S::residual_chi2), field("residual_chi2_dof", &S::residual_chi2_dof),
      field("drift_chi2", &S::drift_chi2), field("drift_dof", &S::drift_dof),
      field("min_radial_speed_mps", &S::min_radial_speed_mps),
      field("max_radial_speed_mps", &S::max_radial_speed_mps));
}
inline auto paper_radar_fields() {
  return std::tuple_cat(common_radar_fields(), paper_only_radar_fields());
}
inline auto batch_radar_fields() {
  return std::tuple_cat(common_radar_fields(), batch_only_radar_fields());
}
template <>
struct Fields<calibration::RadarCalibration> {
  static auto list() {
    return std::tuple_cat(common_radar_fields(), paper_only_radar_fields(),
                          batch_only_radar_fields());
  }
};

// One member of each item as a numpy array over the items: (n,) float64 / int64 / bool, (n, 2)
// for an east/north pair.
template <typename S, typename M>
py::object column_of(const std::vector<S>& items, M S::*member) {
  const auto n = static_cast<py::ssize_t>(items.size());
  if constexpr (std::is_same_v<M, Eigen::Vector2d>) {
    py::array_t<double> a({n, py::ssize_t(2)});
    auto v = a.template mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < n; ++i)
      for (py::ssize_t k = 0; k < 2; ++k) v(i, k) = (items[std::size_t(i)].*member)[k];
    return std::move(a);
  } else {
    using Out =
        std::conditional_t<std::is_same_v<M, bool>, bool,
                           std::conditional_t<std::is_same_v<M, int>, std::int64_t, double>>;
    py::array_t<Out> a(n);
    auto v = a.template mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) v(i) = static_cast<Out>(items[std::size_t(i)].*member);
    return std::move(a);
  }
}

// The fields of `table` over the items, as {name: column_of(...)} in table order.
template <typename S, typename Table>
py::dict columns_of(const std::vector<S>& items, const Table& table) {
  py::dict d;
  std::apply([&](const auto&... f) { ((d[f.first] = column_of(items, f.second)), ...); }, table);
  return d;
}

// A calibration result's per-radar part: `radars` (the records) and `radar_columns()` (the fields
// of `table`, the ones its method fills, as arrays over the radars).
template <typename R, typename Table>
py::class_<R>& def_radars(py::class_<R>& cls, const Table& table) {
  cls.def_readonly("radars", &R::radars);
  cls.def(
      "radar_columns", [table](const R& r) { return columns_of(r.radars, table); },
      "The fields of `radars` this method fills, as {name: array over the radars}.");
  return cls;
}

// def_readonly for every field of the table.
template <typename S, typename Table>
void def_fields(py::class_<S>& cls, const Table& table) {
  std::apply([&](const auto&... f) { (cls.def_readonly(f.first, f.second), ...); }, table);
}

// The Monte Carlo summary (MonteCarloResult.summary(), montecarlo_summary()): one dict per radar.
template <>
struct Fields<calibration::ErrorStats> {
  static auto list() {
    using S = calibration::ErrorStats;
    return std::make_tuple(field("mean_rad", &S::mean_rad), field("std_rad", &S::std_rad),
                           field("best_rad", &S::best_rad), field("worst_rad", &S::worst_rad),
                           field("above_6deg_fraction", &S::above_6deg_fraction));
  }
};
template <>
struct Fields<calibration::RadarSummary> {
  static auto list() {
    using S = calibration::RadarSummary;
    return std::make_tuple(field("before", &S::before), field("after", &S::after),
                           field("worse_fraction", &S::worse_fraction),
                           field("failed_runs", &S::failed_runs));
  }
};

// The fault Monte Carlo summary (FaultMonteCarloResult.summary(), fault_summary()): one dict per
// radar.
template <>
struct Fields<calibration::MethodErrorStats> {
  static auto list() {
    using S = calibration::MethodErrorStats;
    return std::make_tuple(
        field("mean_rad", &S::mean_rad), field("std_rad", &S::std_rad),
        field("rmse_rad", &S::rmse_rad), field("p99_rad", &S::p99_rad),
        field("worst_rad", &S::worst_rad), field("worse_fraction", &S::worse_fraction),
        field("max_worsening_rad", &S::max_worsening_rad), field("failed_runs", &S::failed_runs));
  }
};
template <>
struct Fields<calibration::FaultRadarSummary> {
  static auto list() {
    using S = calibration::FaultRadarSummary;
    return std::make_tuple(field("paper", &S::paper), field("batch", &S::batch),
                           field("compared_runs", &S::compared_runs),
                           field("crb_rms_rad", &S::crb_rms_rad),
                           field("rmse_over_crb", &S::rmse_over_crb));
  }
};

// check_route(): the route's figures, and every sample under "samples".
inline py::dict route_report_dict(const calibration::RouteReport& r) {
  using R = calibration::RouteReport;
  py::dict d = dict_of(
      r, std::make_tuple(field("length_m", &R::length_m), field("duration_s", &R::duration_s),
                         field("min_distance_m", &R::min_distance_m),
                         field("max_distance_m", &R::max_distance_m),
                         field("min_abs_radial_speed_mps", &R::min_abs_radial_speed_mps),
                         field("min_radial_speed_mps", &R::min_radial_speed_mps),
                         field("max_radial_speed_mps", &R::max_radial_speed_mps)));
  d["samples"] = dict_of(r, std::make_tuple(field("time_s", &R::sample_time_s),
                                            field("near_turn", &R::sample_near_turn),
                                            field("distance_m", &R::sample_distance_m),
                                            field("radial_speed_mps", &R::sample_radial_speed_mps),
                                            field("azimuth_rad", &R::sample_azimuth_rad)));
  return d;
}

}  // namespace fmcwnet::python
