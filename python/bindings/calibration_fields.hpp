#pragma once
// The field tables of the calibration results that reach Python as dicts (struct_dict.hpp): the
// Monte Carlo summaries of both studies and the route check. One table per struct, here only.
#include <pybind11/eigen.h>

#include <tuple>

#include "fmcwnet/calibration/faults_montecarlo.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"
#include "struct_dict.hpp"

namespace fmcwnet::python {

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
