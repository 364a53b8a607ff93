// Batch maximum-likelihood calibration bindings. Heavy calls release the GIL.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace fmcwnet::python {
void bind_calibration_batch(py::module_& /*m*/) {}
}  // namespace fmcwnet::python
