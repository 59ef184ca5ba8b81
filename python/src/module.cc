// The slipnav Python module: bindings of the C++ library (docs/python.md).

#include "bindings.h"

#include "slipnav/common/errors.h"

namespace slipnav::python {

std::vector<double> BroadcastDoubles(const py::handle& value, size_t n, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::value_error(what + ": expected a number or an array of numbers");
  if (a.ndim() == 0 || a.size() == 1) return std::vector<double>(n, *a.data());
  if (a.ndim() != 1 || static_cast<size_t>(a.size()) != n)
    throw py::value_error(what + ": expected a number or an array of length " + std::to_string(n));
  return std::vector<double>(a.data(), a.data() + n);
}

size_t CommonLength(const std::vector<std::pair<std::string, py::handle>>& values) {
  size_t n = 1;
  std::string first;
  for (const auto& [name, v] : values) {
    const auto a = py::array::ensure(v);
    if (!a || a.ndim() == 0 || a.size() == 1) continue;
    if (a.ndim() != 1) throw py::value_error(name + ": expected a number or a 1-D array");
    const size_t len = static_cast<size_t>(a.size());
    if (n == 1) {
      n = len;
      first = name;
    } else if (len != n) {
      throw py::value_error(name + ": length " + std::to_string(len) + " differs from " + first + "'s " +
                            std::to_string(n));
    }
  }
  return n;
}

}  // namespace slipnav::python

PYBIND11_MODULE(_slipnav, m) {
  namespace sp = slipnav::python;
  m.doc() = "slipnav: slip-aware planning for wheeled robots over recorded point clouds (C++ bindings)";
  // Bad files and data: the message names the file, the field and the value, as the CLI prints it.
  pybind11::register_exception<slipnav::DataError>(m, "DataError", PyExc_ValueError);
  sp::BindSlip(m);
  sp::BindMaps(m);
  sp::BindPerception(m);
  sp::BindTraversability(m);
  sp::BindPlanner(m);
}
