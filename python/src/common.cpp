#include "common.hpp"

#include <cstring>
#include <map>
#include <new>

#include "latent/core/error.hpp"
#include "latent/process/model.hpp"

namespace latent::python {

std::span<const double> samples_of(const InputArray& x, const std::string& what) {
  if (x.ndim() != 1)
    throw InvalidArgument(what + ": an array of " + std::to_string(x.ndim()) +
                          " dimensions; expected a 1-D series");
  return {x.data(), static_cast<std::size_t>(x.size())};
}

py::array_t<double> to_numpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  if (v.size() > 0)
    std::memcpy(a.mutable_data(), v.data(), static_cast<std::size_t>(v.size()) * sizeof(double));
  return a;
}

py::array_t<double> to_numpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k) w(i, k) = m(i, k);
  return a;
}

py::array_t<double> to_numpy(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(double));
  return a;
}

py::array_t<std::int64_t> to_numpy(const std::vector<std::int64_t>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(std::int64_t));
  return a;
}

py::array_t<std::int64_t> to_numpy(const Eigen::VectorXi& v) {
  py::array_t<std::int64_t> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return a;
}

namespace {
// Created once at import and never destroyed: a static py::object would be released after the
// interpreter has finalised.
py::object* estimation_error_type = nullptr;
}  // namespace

py::object estimation_error() { return *estimation_error_type; }

void register_errors(py::module_& m) {
  estimation_error_type = new py::object(py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("latent.EstimationError",
                                "The estimation failed (where the latent CLI exits with code 3): "
                                "a fit that did not converge or produced NaN/Inf, or another "
                                "error of the library. For a failed fit, `.result` holds the "
                                "result object (status, message and the estimates reached).",
                                PyExc_RuntimeError, nullptr)));
  if (!*estimation_error_type) throw py::error_already_set();
  m.attr("EstimationError") = *estimation_error_type;
  py::register_local_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const py::builtin_exception&) {
      throw;  // pybind11's own (TypeError, ...): its default translator
    } catch (const py::error_already_set&) {
      throw;
    } catch (const std::bad_alloc&) {
      throw;  // MemoryError
    } catch (const std::exception& e) {
      PyErr_SetString(estimation_error_type->ptr(), e.what());
    }
  });
}

// "WN", "GM[1]", "GM[2]": a component's code, with its rank where the code repeats.
std::vector<std::string> component_labels(const process::Model& m) {
  std::map<std::string, int> count, seen;
  for (std::size_t k = 0; k < m.size(); ++k) ++count[std::string(m[k].code())];
  std::vector<std::string> labels;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const std::string code(m[k].code());
    labels.push_back(count[code] > 1 ? code + "[" + std::to_string(++seen[code]) + "]" : code);
  }
  return labels;
}

// A parameter's unit with the signal unit in place of ◇, as the CLI prints it: "(rad/s)²" for
// "◇²" and "rad/s", "unit²" when the signal unit is unknown.
std::string parameter_unit(std::string u, const std::string& signal) {
  const std::string mark = "◇";
  const std::string rep = signal.empty()                          ? std::string("unit")
                          : signal.find('/') != std::string::npos ? "(" + signal + ")"
                                                                  : signal;
  for (auto p = u.find(mark); p != std::string::npos; p = u.find(mark, p + rep.size()))
    u.replace(p, mark.size(), rep);
  return u;
}

std::vector<std::string> parameter_units(const process::Model& m, const std::string& signal) {
  std::vector<std::string> units;
  for (std::size_t k = 0; k < m.size(); ++k)
    for (const auto& info : m[k].parameter_info())
      units.push_back(parameter_unit(info.unit, signal));
  return units;
}

}  // namespace latent::python
