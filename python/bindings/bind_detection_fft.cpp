// FFT chain, CFAR, CRB and zoom-mode bindings. Heavy calls release the GIL.
#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace fmcwnet::python {
void bind_detection_fft(py::module_& /*m*/) {}
}  // namespace fmcwnet::python
