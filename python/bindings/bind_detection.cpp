// Detection bindings (Choi 2018): Waveform, the frame simulator, the smoothed autocorrelation,
// model order, the MUSIC spectrum and the paper's detector. Cubes: numpy complex64 / complex128 of
// shape (L, P, N); heavy calls release the GIL. Stubs: the detection section of _core.pyi.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/angles.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/autocorrelation.hpp>
#include <fmcwnet/detection/music.hpp>
#include <fmcwnet/detection/range_doppler.hpp>
#include <fmcwnet/detection/simulation.hpp>
#include <fmcwnet/detection/subspace.hpp>
#include <fmcwnet/detection/waveform.hpp>

#include "cube_arg.hpp"
#include "grid_arg.hpp"

#include <cmath>
#include <complex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

using namespace fmcwnet::detection;

template <typename T>
void require_finite(CubeView<T> c) {
  for (std::size_t i = 0; i < c.size(); ++i)
    FMCWNET_REQUIRE(std::isfinite(c.data[i].real()) && std::isfinite(c.data[i].imag()),
                    "cube has a non-finite sample at [" << i / (static_cast<std::size_t>(c.P) * c.N)
                                                        << ", " << (i / c.N) % c.P << ", "
                                                        << i % c.N << "]");
}

py::array_t<std::complex<double>> complex_array(const std::vector<std::complex<double>>& v) {
  return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<std::complex<double>> cube_array(const CubeD& c) {
  py::array_t<std::complex<double>> a({c.L, c.P, c.N});
  std::copy(c.data.begin(), c.data.end(), a.mutable_data());
  return a;
}

Subarray subarray_of(const Triple& t) {
  return {std::get<0>(t), std::get<1>(t), std::get<2>(t)};
}
Triple triple_of(const Subarray& s) {
  return {s.L1, s.L2, s.L3};
}

std::string sampling_name(Sampling s) {
  return s == Sampling::kReal ? "real" : "complex";
}
Sampling sampling_of(const std::string& s) {
  FMCWNET_REQUIRE(s == "complex" || s == "real",
                  "waveform.sampling must be 'complex' or 'real', got '" << s << "'");
  return s == "real" ? Sampling::kReal : Sampling::kComplex;
}

const char* clutter_name(ClutterMitigation c) {
  switch (c) {
    case ClutterMitigation::kNone:
      return "none";
    case ClutterMitigation::kMean:
      return "mean";
    case ClutterMitigation::kSubspace:
      return "subspace";
  }
  return "none";
}
ClutterMitigation clutter_of(const std::string& s) {
  if (s == "none") return ClutterMitigation::kNone;
  if (s == "mean") return ClutterMitigation::kMean;
  FMCWNET_REQUIRE(s == "subspace",
                  "estimator.clutter must be 'none', 'mean' or 'subspace', got '" << s << "'");
  return ClutterMitigation::kSubspace;
}

OrderRule rule_of(const std::string& s) {
  FMCWNET_REQUIRE(
      s == "mdl" || s == "aic",
      "estimator.model_order must be 'mdl', 'aic' or an integer K >= 1, got '" << s << "'");
  return s == "mdl" ? OrderRule::kMdl : OrderRule::kAic;
}

ModelOrderOptions order_of(const py::object& o) {
  if (py::isinstance<py::str>(o)) return {rule_of(o.cast<std::string>()), 1};
  FMCWNET_REQUIRE(py::isinstance<py::int_>(o) && !py::isinstance<py::bool_>(o),
                  "estimator.model_order must be 'mdl', 'aic' or an integer K >= 1");
  const long k = o.cast<long>();
  FMCWNET_REQUIRE(k >= 1 && k < (1L << 30),
                  "estimator.model_order: a fixed K must be >= 1, got " << k);
  return {OrderRule::kFixed, static_cast<int>(k)};
}
py::object order_object(const ModelOrderOptions& o) {
  if (o.rule == OrderRule::kFixed) return py::int_(o.fixed);
  return py::str(o.rule == OrderRule::kMdl ? "mdl" : "aic");
}

void check_options(const MusicOptions& o) {  // shape-independent checks, at construction
  FMCWNET_REQUIRE(o.subarray.L1 >= 1 && o.subarray.L2 >= 1 && o.subarray.L3 >= 1,
                  "estimator.subarray: every size must be >= 1, got ("
                      << o.subarray.L1 << ", " << o.subarray.L2 << ", " << o.subarray.L3 << ")");
  check_grid(o.grid, "estimator");
  FMCWNET_REQUIRE(o.threads >= 0,
                  "estimator.threads must be >= 0 (0 = all cores), got " << o.threads);
}

// Physical axes of the paper-mode grid (eq. (22) corrected, tone_map.hpp): the separable map (axes
// cannot carry the model's range-dependent terms; detections do, by a fraction of a grid cell).
struct Axes {
  std::vector<double> range_m, velocity_mps, azimuth_rad;
};
Axes grid_axes(Waveform w, const Grid& g) {
  w.model = SignalModel{false, false, false};
  Axes a;
  for (int q = 0; q < g.Q; ++q)
    a.range_m.push_back(target_of_tone(w, g.tone(q, g.G / 2, g.W / 2)).range_m);
  for (int i = 0; i < g.G; ++i)
    a.velocity_mps.push_back(target_of_tone(w, g.tone(0, i, g.W / 2)).radial_velocity_mps);
  for (int i = 0; i < g.W; ++i) {
    const double s = g.spatial(i) * w.wavelength_m() / w.spacing_m();
    a.azimuth_rad.push_back(std::abs(s) <= 1.0 ? std::asin(s) : std::nan(""));
  }
  return a;
}

struct MusicSpectrumPy {
  MusicSpectrumResult r;
  Axes axes;
};

py::array_t<double> max_projection(const Spectrum& s, bool over_azimuth) {
  const Grid& g = s.grid;
  py::array_t<double> out({g.Q, over_azimuth ? g.G : g.W});
  auto o = out.mutable_unchecked<2>();
  for (int q = 0; q < g.Q; ++q)
    for (int j = 0; j < (over_azimuth ? g.G : g.W); ++j) o(q, j) = 0.0;
  for (int q = 0; q < g.Q; ++q)
    for (int gi = 0; gi < g.G; ++gi)
      for (int w = 0; w < g.W; ++w) {
        const double v = s.at(q, gi, w);
        double& d = over_azimuth ? o(q, gi) : o(q, w);
        d = std::max(d, v);
      }
  return out;
}

}  // namespace

void bind_detection(py::module_& m) {
  // ---- waveform ----
  py::class_<SignalModel>(
      m, "SignalModel",
      "Terms of the exact de-chirped phase the data hold (tone_map.hpp); all on "
      "by default, off only for data already compensated for a term.")
      .def(py::init([](bool coupling, bool migration, bool instantaneous) {
             return SignalModel{coupling, migration, instantaneous};
           }),
           py::arg("range_doppler_coupling") = true, py::arg("range_migration") = true,
           py::arg("instantaneous_frequency") = true)
      .def_readwrite("range_doppler_coupling", &SignalModel::range_doppler_coupling)
      .def_readwrite("range_migration", &SignalModel::range_migration)
      .def_readwrite("instantaneous_frequency", &SignalModel::instantaneous_frequency)
      .def("__eq__",
           [](const SignalModel& a, const SignalModel& b) {
             return a.range_doppler_coupling == b.range_doppler_coupling &&
                    a.range_migration == b.range_migration &&
                    a.instantaneous_frequency == b.instantaneous_frequency;
           })
      .def("__repr__", [](const SignalModel& s) {
        auto b = [](bool x) { return x ? std::string("True") : std::string("False"); };
        return "SignalModel(range_doppler_coupling=" + b(s.range_doppler_coupling) +
               ", range_migration=" + b(s.range_migration) +
               ", instantaneous_frequency=" + b(s.instantaneous_frequency) + ")";
      });

  py::class_<Waveform>(m, "Waveform",
                       "FMCW waveform and receive array (Choi 2018, section 2). SI units.")
      .def(py::init([](double carrier, double bandwidth, double chirp, double interval, double fs,
                       int n, int p, int l, double spacing, const std::string& sampling,
                       std::optional<double> fov, std::optional<double> max_range,
                       const SignalModel& model, int tx) {
             Waveform w;
             w.carrier_hz = carrier;
             w.bandwidth_hz = bandwidth;
             w.chirp_s = chirp;
             w.chirp_interval_s = interval;
             w.sample_rate_hz = fs;
             w.samples_per_chirp = n;
             w.chirps_per_frame = p;
             w.rx = l;
             w.element_spacing_m = spacing;
             w.sampling = sampling_of(sampling);
             w.stated_field_of_view_rad = fov;
             w.required_max_range_m = max_range;
             w.model = model;
             w.tx = tx;
             return w;
           }),
           py::arg("carrier_hz") = 24.025e9, py::arg("bandwidth_hz") = 200e6,
           py::arg("chirp_s") = 204.8e-6, py::arg("chirp_interval_s") = 250e-6,
           py::arg("sample_rate_hz") = 12.5e6, py::arg("samples_per_chirp") = 2560,
           py::arg("chirps_per_frame") = 64, py::arg("rx") = 2, py::arg("element_spacing_m") = 0.0,
           py::arg("sampling") = "complex", py::arg("stated_field_of_view_rad") = py::none(),
           py::arg("required_max_range_m") = py::none(), py::arg("model") = SignalModel{},
           py::arg("tx") = 1)
      .def_readwrite("carrier_hz", &Waveform::carrier_hz)
      .def_readwrite("bandwidth_hz", &Waveform::bandwidth_hz)
      .def_readwrite("chirp_s", &Waveform::chirp_s)
      .def_readwrite("chirp_interval_s", &Waveform::chirp_interval_s)
      .def_readwrite("sample_rate_hz", &Waveform::sample_rate_hz)
      .def_readwrite("samples_per_chirp", &Waveform::samples_per_chirp)
      .def_readwrite("chirps_per_frame", &Waveform::chirps_per_frame)
      .def_readwrite("rx", &Waveform::rx)
      .def_readwrite("tx", &Waveform::tx)
      .def_property_readonly("elements", &Waveform::elements)
      .def_property_readonly("slot_s", &Waveform::slot_s)
      .def_readwrite("element_spacing_m", &Waveform::element_spacing_m)
      .def_property(
          "sampling", [](const Waveform& w) { return sampling_name(w.sampling); },
          [](Waveform& w, const std::string& s) { w.sampling = sampling_of(s); })
      .def_readwrite("stated_field_of_view_rad", &Waveform::stated_field_of_view_rad)
      .def_readwrite("required_max_range_m", &Waveform::required_max_range_m)
      .def_readwrite("model", &Waveform::model)
      .def_property_readonly("slope_hz_per_s", &Waveform::slope_hz_per_s)
      .def_property_readonly("wavelength_m", &Waveform::wavelength_m)
      .def_property_readonly("spacing_m", &Waveform::spacing_m)
      .def_property_readonly("sample_period_s", &Waveform::sample_period_s)
      .def_property_readonly("sampled_bandwidth_hz", &Waveform::sampled_bandwidth_hz)
      .def_property_readonly("range_resolution_m", &Waveform::range_resolution_m)
      .def_property_readonly("max_range_m", &Waveform::max_range_m)
      .def_property_readonly("velocity_resolution_mps", &Waveform::velocity_resolution_mps)
      .def_property_readonly("max_velocity_mps", &Waveform::max_velocity_mps)
      .def_property_readonly("field_of_view_rad", &Waveform::field_of_view_rad)
      .def_property_readonly("frame_duration_s", &Waveform::frame_duration_s)
      .def("validate", &Waveform::validate,
           "ValueError naming the field when the combination is not a valid radar.")
      .def("__repr__", [](const Waveform& w) {
        return "Waveform(carrier_hz=" + std::to_string(w.carrier_hz) +
               ", bandwidth_hz=" + std::to_string(w.bandwidth_hz) +
               ", samples_per_chirp=" + std::to_string(w.samples_per_chirp) +
               ", chirps_per_frame=" + std::to_string(w.chirps_per_frame) +
               ", rx=" + std::to_string(w.rx) + ")";
      });
  m.def("choi2018_waveform", &choi2018_waveform, "The paper's radar preset (docs/detection.md).");
  m.def(
      "doppler_hz", &doppler_hz, py::arg("waveform"), py::arg("radial_velocity_mps"),
      py::arg("range_m"),
      "The motion model's Doppler frequency 2 v f_D / c (f_D: the mean instantaneous frequency of "
      "the echo under waveform.model); a slot started dt later (TDM-MIMO) sees the phase advanced "
      "by "
      "2 pi doppler_hz dt.");

  // ---- simulation ----
  py::class_<Scatterer>(m, "Scatterer", "One point scatterer of the frame simulator (SI units).")
      .def(py::init([](double r, double az, double v, double snr, std::optional<double> amp,
                       std::optional<double> ph) {
             Scatterer s = point_target(r, az, v, snr);
             s.amplitude = amp;
             s.phase_rad = ph;
             return s;
           }),
           py::arg("range_m") = 100.0, py::arg("azimuth_rad") = 0.0,
           py::arg("radial_velocity_mps") = 0.0, py::arg("snr_db") = 20.0,
           py::arg("amplitude") = py::none(), py::arg("phase_rad") = py::none())
      .def_readwrite("range_m", &Scatterer::range_m)
      .def_readwrite("azimuth_rad", &Scatterer::azimuth_rad)
      .def_readwrite("radial_velocity_mps", &Scatterer::radial_velocity_mps)
      .def_readwrite("snr_db", &Scatterer::snr_db)
      .def_readwrite("amplitude", &Scatterer::amplitude)
      .def_readwrite("phase_rad", &Scatterer::phase_rad);

  py::class_<SimulationOptions>(m, "SimulationOptions",
                                "Frame simulator settings (simulation.hpp).")
      .def(py::init([](std::vector<Scatterer> targets, std::vector<Scatterer> clutter,
                       std::optional<double> leak, double leak_range, double drift,
                       double noise_power, bool noise, int adc_bits, double full_scale,
                       std::uint64_t seed) {
             SimulationOptions o;
             o.targets = std::move(targets);
             o.clutter = std::move(clutter);
             o.leakage_snr_db = leak;
             o.leakage_range_m = leak_range;
             o.leakage_drift_hz = drift;
             o.noise_power = noise_power;
             o.noise = noise;
             o.adc_bits = adc_bits;
             o.adc_full_scale = full_scale;
             o.seed = seed;
             return o;
           }),
           py::arg("targets") = std::vector<Scatterer>{},
           py::arg("clutter") = std::vector<Scatterer>{}, py::arg("leakage_snr_db") = py::none(),
           py::arg("leakage_range_m") = 0.3, py::arg("leakage_drift_hz") = 0.0,
           py::arg("noise_power") = 1.0, py::arg("noise") = true, py::arg("adc_bits") = 0,
           py::arg("adc_full_scale") = 0.0, py::arg("seed") = 1)
      .def_readwrite("targets", &SimulationOptions::targets)
      .def_readwrite("clutter", &SimulationOptions::clutter)
      .def_readwrite("leakage_snr_db", &SimulationOptions::leakage_snr_db)
      .def_readwrite("leakage_range_m", &SimulationOptions::leakage_range_m)
      .def_readwrite("leakage_drift_hz", &SimulationOptions::leakage_drift_hz)
      .def_readwrite("noise_power", &SimulationOptions::noise_power)
      .def_readwrite("noise", &SimulationOptions::noise)
      .def_readwrite("adc_bits", &SimulationOptions::adc_bits)
      .def_readwrite("adc_full_scale", &SimulationOptions::adc_full_scale)
      .def_readwrite("seed", &SimulationOptions::seed);

  py::class_<SimulationResult>(m, "SimulationResult")
      .def_property_readonly("cube", [](const SimulationResult& r) { return cube_array(r.cube); })
      .def_property_readonly(
          "target_amplitudes",
          [](const SimulationResult& r) { return complex_array(r.target_amplitudes); })
      .def_property_readonly(
          "clutter_amplitudes",
          [](const SimulationResult& r) { return complex_array(r.clutter_amplitudes); })
      .def_readonly("noise_power", &SimulationResult::noise_power);

  m.def("simulate_frame", &simulate_frame, py::arg("waveform"), py::arg("options"),
        py::call_guard<py::gil_scoped_release>(),
        "One frame of beat samples, (L, P, N) complex128 (seeded).");

  // ---- estimator ----
  py::class_<MusicOptions>(m, "MusicOptions", "The paper's MUSIC estimator settings (music.hpp).")
      .def(py::init([](Triple subarray, Triple grid, const py::object& order,
                       const std::string& clutter, bool fb, int threads) {
             MusicOptions o;
             o.subarray = subarray_of(subarray);
             o.grid = grid_of(grid);
             o.model_order = order_of(order);
             o.clutter = clutter_of(clutter);
             o.forward_backward = fb;
             o.threads = threads;
             check_options(o);
             return o;
           }),
           py::arg("subarray") = Triple{8, 8, 2}, py::arg("grid") = Triple{512, 128, 64},
           py::arg("model_order") = py::str("mdl"), py::arg("clutter") = "none",
           py::arg("forward_backward") = false, py::arg("threads") = 0)
      .def_property(
          "subarray", [](const MusicOptions& o) { return triple_of(o.subarray); },
          [](MusicOptions& o, Triple t) {
            o.subarray = subarray_of(t);
            check_options(o);
          })
      .def_property(
          "grid", [](const MusicOptions& o) { return triple_of(o.grid); },
          [](MusicOptions& o, Triple t) {
            o.grid = grid_of(t);
            check_options(o);
          })
      .def_property(
          "model_order", [](const MusicOptions& o) { return order_object(o.model_order); },
          [](MusicOptions& o, const py::object& v) { o.model_order = order_of(v); })
      .def_property(
          "clutter", [](const MusicOptions& o) { return std::string(clutter_name(o.clutter)); },
          [](MusicOptions& o, const std::string& s) { o.clutter = clutter_of(s); })
      .def_readwrite("forward_backward", &MusicOptions::forward_backward)
      .def_property(
          "threads", [](const MusicOptions& o) { return o.threads; },
          [](MusicOptions& o, int t) {
            o.threads = t;
            check_options(o);
          });

  py::class_<AutocorrelationResult>(m, "AutocorrelationResult")
      .def_readonly("matrix", &AutocorrelationResult::R)
      .def_readonly("snapshots", &AutocorrelationResult::snapshots)
      .def_readonly("effective_snapshots", &AutocorrelationResult::effective_snapshots);

  m.def(
      "check_cube",
      [](const py::object& cube, const std::optional<Waveform>& waveform) {
        with_cube(cube, [&](auto v) {
          if (waveform)
            check_cube(v, *waveform, "detect");
          else
            require_finite(v);
        });
      },
      py::arg("cube"), py::arg("waveform") = py::none(),
      "The detectors' cube rule (range_doppler.hpp check_cube): a complex64/complex128 (L, P, N) "
      "array of finite samples, with the waveform's shape when one is given; fmcwnet.InputError.");

  m.def(
      "autocorrelation",
      [](const py::object& cube, Triple subarray, bool fb, int threads, const std::string& method) {
        FMCWNET_REQUIRE(
            method == "structured" || method == "hermitian_product",
            "method must be 'structured' or 'hermitian_product', got '" << method << "'");
        FMCWNET_REQUIRE(threads >= 0, "threads must be >= 0 (0 = all cores), got " << threads);
        AutocorrelationOptions o;
        o.subarray = subarray_of(subarray);
        o.forward_backward = fb;
        o.threads = threads;
        o.method = method == "structured" ? AutocorrelationMethod::kStructured
                                          : AutocorrelationMethod::kHermitianProduct;
        return with_cube(cube, [&](auto v) {
          require_finite(v);
          return smoothed_autocorrelation(v, o);
        });
      },
      py::arg("cube"), py::arg("subarray") = Triple{8, 8, 2}, py::arg("forward_backward") = false,
      py::arg("threads") = 0, py::arg("method") = "structured",
      "Smoothed 3D autocorrelation, eqs. (16)-(17) normalized by M (autocorrelation.hpp).");

  m.def(
      "model_order",
      [](const Eigen::VectorXd& eigenvalues, double snapshots, const std::string& rule) {
        return model_order(eigenvalues, snapshots, {rule_of(rule), 1});
      },
      py::arg("eigenvalues"), py::arg("snapshots"), py::arg("rule") = "mdl",
      "MDL or AIC (Wax-Kailath 1985).");

  py::class_<MusicSpectrumPy>(m, "MusicSpectrum",
                              "Paper-mode 3D pseudo-spectrum on the (Q, G, W) grid.")
      .def_property_readonly("values",
                             [](const MusicSpectrumPy& s) {
                               const Grid& g = s.r.spectrum.grid;
                               py::array_t<double> a({g.Q, g.G, g.W});
                               std::copy(s.r.spectrum.values.begin(), s.r.spectrum.values.end(),
                                         a.mutable_data());
                               return a;
                             })
      .def_property_readonly("model_order",
                             [](const MusicSpectrumPy& s) { return s.r.model_order; })
      .def_property_readonly("eigenvalues",
                             [](const MusicSpectrumPy& s) { return s.r.eigenvalues; })
      .def_property_readonly("range_m", [](const MusicSpectrumPy& s) { return s.axes.range_m; })
      .def_property_readonly("radial_velocity_mps",
                             [](const MusicSpectrumPy& s) { return s.axes.velocity_mps; })
      .def_property_readonly("azimuth_rad",
                             [](const MusicSpectrumPy& s) { return s.axes.azimuth_rad; })
      .def(
          "range_doppler",
          [](const MusicSpectrumPy& s) { return max_projection(s.r.spectrum, true); },
          "(Q, G) max over azimuth (like Figs 17a-19a).")
      .def(
          "range_azimuth",
          [](const MusicSpectrumPy& s) { return max_projection(s.r.spectrum, false); },
          "(Q, W) max over Doppler (like Figs 17b-19b).");

  m.def(
      "music_spectrum",
      [](const py::object& cube, const Waveform& w, const MusicOptions& o,
         const std::string& method) {
        FMCWNET_REQUIRE(method == "fast" || method == "direct",
                        "method must be 'fast' or 'direct', got '" << method << "'");
        MusicSpectrumPy out;
        out.r = with_cube(
            cube, [&](auto v) { return music_frame_spectrum(v, w, o, method == "direct"); });
        out.axes = grid_axes(w, out.r.spectrum.grid);
        return out;
      },
      py::arg("cube"), py::arg("waveform"), py::arg("options") = MusicOptions{},
      py::arg("method") = "fast",
      "Paper-mode pseudo-spectrum (after the options' clutter mitigation); 'direct' is the slow "
      "reference.");

  py::class_<Detection>(m, "Detection",
                        "One detected target (SI; azimuth positive toward element 0).")
      .def(py::init([](double r, double az, double v, double p) {
             return Detection{r, az, v, p};
           }),
           py::arg("range_m") = 0.0, py::arg("azimuth_rad") = 0.0,
           py::arg("radial_velocity_mps") = 0.0, py::arg("power_db") = 0.0)
      .def_readwrite("range_m", &Detection::range_m)
      .def_readwrite("azimuth_rad", &Detection::azimuth_rad)
      .def_readwrite("radial_velocity_mps", &Detection::radial_velocity_mps)
      .def_readwrite("power_db", &Detection::power_db)
      .def_property_readonly("azimuth_deg",
                             [](const Detection& d) { return rad_to_deg(d.azimuth_rad); })
      .def("__repr__", [](const Detection& d) {
        return "Detection(range_m=" + std::to_string(d.range_m) +
               ", azimuth_deg=" + std::to_string(rad_to_deg(d.azimuth_rad)) +
               ", radial_velocity_mps=" + std::to_string(d.radial_velocity_mps) +
               ", power_db=" + std::to_string(d.power_db) + ")";
      });

  py::class_<DetectionResult>(m, "DetectionResult")
      .def(py::init<>())
      .def_readwrite("model_order", &DetectionResult::model_order)
      .def_readwrite("detections", &DetectionResult::detections)
      .def_readwrite("objects", &DetectionResult::objects)
      .def_readwrite("windows_dropped", &DetectionResult::windows_dropped)
      .def_readwrite("extended_fits", &DetectionResult::extended_fits)
      .def("to_dict", [](const DetectionResult& r) {
        py::list dets;
        for (const Detection& d : r.detections) {
          py::dict e;
          e["range_m"] = d.range_m;
          e["azimuth_deg"] = rad_to_deg(d.azimuth_rad);
          e["radial_velocity_mps"] = d.radial_velocity_mps;
          e["power_db"] = d.power_db;
          dets.append(e);
        }
        py::dict out;
        out["model_order"] = r.model_order;
        out["detections"] = dets;
        return out;
      });
}

}  // namespace fmcwnet::python
