#pragma once
// Shared by the calibration binding files: a layout argument given as a _core.Layout or as the
// name of a built-in layout.
#include <fmcwnet/calibration/layout.hpp>

#include <string>
#include <variant>

namespace fmcwnet::python {

using LayoutArg = std::variant<calibration::Layout, std::string>;

inline calibration::Layout layout_of(const LayoutArg& layout) {
  return std::holds_alternative<std::string>(layout)
             ? calibration::builtin_layout(std::get<std::string>(layout))
             : std::get<calibration::Layout>(layout);
}

}  // namespace fmcwnet::python
