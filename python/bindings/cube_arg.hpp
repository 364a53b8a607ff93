#pragma once
// Shared by the detection binding files: a numpy cube argument as a CubeView.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/cube.hpp>

#include <complex>
#include <string>

namespace fmcwnet::python {

namespace py = pybind11;

// Calls f(CubeView<T>) with the GIL released on a complex64 / complex128 (L, P, N) array (copied
// to C order when it is not); ValueError on any other rank or dtype.
template <typename F>
auto with_cube(const py::object& obj, F&& f) {
  FMCWNET_REQUIRE(py::isinstance<py::array>(obj),
                  "cube must be a numpy array of complex64 or complex128");
  const auto arr = py::reinterpret_borrow<py::array>(obj);
  FMCWNET_REQUIRE(
      arr.ndim() == 3,
      "cube must have rank 3 (L, P, N) = (rx, chirps, samples), got rank " << arr.ndim());
  auto run = [&](auto tag) {
    using T = decltype(tag);
    const auto a = py::array_t<std::complex<T>, py::array::c_style>::ensure(obj);
    FMCWNET_REQUIRE(a, "cube could not be read as a C-contiguous array");
    const detection::CubeView<T> v{a.data(), static_cast<int>(a.shape(0)),
                                   static_cast<int>(a.shape(1)), static_cast<int>(a.shape(2))};
    py::gil_scoped_release release;
    return f(v);
  };
  const py::dtype dt = arr.dtype();
  if (dt.equal(py::dtype::of<std::complex<float>>())) return run(float{});
  FMCWNET_REQUIRE(
      dt.equal(py::dtype::of<std::complex<double>>()),
      "cube must have dtype complex64 or complex128 (I + jQ), got " << std::string(py::str(dt)));
  return run(double{});
}

}  // namespace fmcwnet::python
