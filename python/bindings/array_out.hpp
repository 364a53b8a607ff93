#pragma once
// Shared by the binding files: a flat std::vector (C order) returned as a numpy array of a shape
// (default: its length).
#include <pybind11/numpy.h>

#include <algorithm>
#include <vector>

namespace fmcwnet::python {

namespace py = pybind11;

template <typename T>
py::array_t<T> array_of(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

template <typename T>
py::array_t<T> array_of(const std::vector<T>& v) {
  return array_of(v, {static_cast<py::ssize_t>(v.size())});
}

}  // namespace fmcwnet::python
