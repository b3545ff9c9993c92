// What the two translation units of the Python module share: NumPy
// conversions of vectors and batches, checked against a problem's bounds,
// and the binding of Python optimizers (optimizer_adapter.cpp).
#pragma once

#include "problems/encoding.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <span>
#include <string>
#include <vector>

namespace deconflict::python {

namespace py = pybind11;

// A C-contiguous array of doubles (anything else is converted on the way in).
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

py::array_t<double> to_array(const std::vector<double>& values);

// The vectors of x (one vector, or a 2-D batch of one vector per row), row
// after row: x's own buffer when every value lies within the bounds, else a
// copy in `copy` with the values within rounding of a bound snapped onto it.
// InputError naming the row and component of a value further out, or a
// vector of the wrong size. rows: how many vectors.
std::span<const double> checked_rows(const Array& x, const Bounds& bounds, std::vector<double>& copy,
                                     std::size_t& rows);

// register_optimizer / unregister_optimizer for optimizers written in Python,
// and the Run they are handed.
void bind_python_optimizers(py::module_& m);

}  // namespace deconflict::python
