#pragma once
// The pieces of the slipnav Python module (_slipnav), one translation unit per library, and the
// conversions they share. Units as in the library: SI and radians.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "slipnav/slip/slip_index.h"

namespace slipnav::python {

namespace py = pybind11;

void BindSlip(py::module_& m);
void BindMaps(py::module_& m);
void BindPerception(py::module_& m);
void BindTraversability(py::module_& m);
void BindPlanner(py::module_& m);

/// An (N, 3) array of points (float32 or float64, as the points are).
template <typename Scalar>
py::array_t<Scalar> PointsToArray(const std::vector<Eigen::Matrix<Scalar, 3, 1>>& points) {
  py::array_t<Scalar> a({static_cast<py::ssize_t>(points.size()), static_cast<py::ssize_t>(3)});
  auto v = a.template mutable_unchecked<2>();
  for (size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) v(static_cast<py::ssize_t>(i), k) = points[i][k];
  return a;
}

/// Points from an (N, 3) array of any real type; `what` names the argument in the error.
template <typename Scalar>
std::vector<Eigen::Matrix<Scalar, 3, 1>> ArrayToPoints(const py::handle& array, const char* what) {
  const auto a = py::array_t<Scalar, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": expected an (N, 3) array of numbers");
  const auto v = a.template unchecked<2>();
  std::vector<Eigen::Matrix<Scalar, 3, 1>> out(static_cast<size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<size_t>(i)] = {v(i, 0), v(i, 1), v(i, 2)};
  return out;
}

/// The slip model's δ by name: "rules" (the paper) or "mechanics"; `what` names the argument.
inline slip::DeltaModel DeltaModelOf(const std::string& name, const std::string& what = "delta_model") {
  if (name == "rules") return slip::DeltaModel::kRules;
  if (name == "mechanics") return slip::DeltaModel::kMechanics;
  throw py::value_error(what + ": unknown value '" + name + "' (known: rules, mechanics)");
}

/// A 1-D float64 array of `n` values from a scalar or an array of length n (broadcast); `what`
/// names the argument in the error.
std::vector<double> BroadcastDoubles(const py::handle& value, size_t n, const std::string& what);

/// The length every array argument agrees on (1 when all are scalars); throws naming the first
/// that disagrees.
size_t CommonLength(const std::vector<std::pair<std::string, py::handle>>& values);

}  // namespace slipnav::python
