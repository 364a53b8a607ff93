#pragma once
// Shared by the binding files: a C++ result struct as a Python dict, from one field table per
// struct (Fields<S>::list(): (name, member) pairs). Members whose type has a table become nested
// dicts; a std::vector of such structs becomes a list of dicts.
#include <pybind11/pybind11.h>

#include <tuple>
#include <utility>
#include <vector>

namespace fmcwnet::python {

namespace py = pybind11;

template <typename S>
struct Fields;  // specialized per struct: static auto list() { return
                // std::make_tuple(field(...)...); }

template <typename S, typename M>
std::pair<const char*, M S::*> field(const char* name, M S::*member) {
  return {name, member};
}

template <typename T, typename = void>
struct HasFields : std::false_type {};
template <typename T>
struct HasFields<T, std::void_t<decltype(Fields<T>::list())>> : std::true_type {};

template <typename S>
py::dict dict_of(const S& s);

template <typename M>
py::object value_of(const M& v) {
  if constexpr (HasFields<M>::value) {
    return dict_of(v);
  } else {
    return py::cast(v);
  }
}

// The fields of `table` (a tuple of field(...)) of s; dict_of(s) uses Fields<S>::list().
template <typename S, typename Table>
py::dict dict_of(const S& s, const Table& table) {
  py::dict d;
  std::apply([&](const auto&... f) { ((d[f.first] = value_of(s.*(f.second))), ...); }, table);
  return d;
}

template <typename S>
py::dict dict_of(const S& s) {
  return dict_of(s, Fields<S>::list());
}

template <typename S>
py::list list_of(const std::vector<S>& items) {
  py::list out;
  for (const S& s : items) out.append(dict_of(s));
  return out;
}

}  // namespace fmcwnet::python
