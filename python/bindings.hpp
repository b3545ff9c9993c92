// What the two translation units of the Python module share: NumPy
// conversions of vectors and batches, checked against a problem's bounds,
// and the binding of Python optimizers (optimizer_adapter.cpp).
#pragma once

#include "problems/encoding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace deconflict::python {

namespace py = pybind11;

// A C-contiguous array of doubles (anything else is converted on the way in).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> to_array(const std::vector<double>& values);

// The rows of x (one vector or a 2-D batch, one vector per row), each with
// bounds.size() components within the bounds (up to rounding, which is
// snapped onto them). InputError naming the row and component otherwise.
std::vector<std::vector<double>> checked_rows(const Array& x, const Bounds& bounds);

// register_optimizer / unregister_optimizer for optimizers written in Python,
// and the Run they are handed.
void bind_python_optimizers(py::module_& m);

}  // namespace deconflict::python
