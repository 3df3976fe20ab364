// latent.Model (process::Model) and latent.simulate.
#include <cmath>
#include <cstdint>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "common.hpp"
#include "latent/core/error.hpp"
#include "latent/core/message.hpp"
#include "latent/core/random.hpp"
#include "latent/core/series.hpp"
#include "latent/process/model.hpp"

namespace latent::python {
namespace {

// The CLI's wording for a model text that does not parse ("model 'WN(': model text, column 4:
// ..."), so that a script sees the same message from `latent fit --model` and latent.fit.
process::Model parse_model(const std::string& text, double rate_hz) {
  process::Model m;
  try {
    m = process::Model::parse(text);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("model '" + truncate_for_message(text) + "': " + e.what());
  }
  require_valid_rate(rate_hz, "rate");
  m.set_rate_hz(rate_hz);
  return m;
}

std::string model_repr(const process::Model& m) {
  return "latent.Model(" + py::repr(py::str(m.to_string())).cast<std::string>() +
         ", rate=" + py::repr(py::float_(m.rate_hz())).cast<std::string>() + ")";
}

py::array_t<double> simulate(const process::Model& model, std::int64_t n, double rate_hz,
                             std::uint64_t seed) {
  if (n < 1)
    throw InvalidArgument("n = " + std::to_string(n) + ": expected a number of samples ≥ 1");
  require_valid_rate(rate_hz, "rate");
  process::Model m(model);  // our copy: another thread may change `model` meanwhile
  if (!m.has_values())
    throw InvalidArgument("model '" + truncate_for_message(m.to_string()) +
                          "': every parameter needs a value to simulate, e.g. "
                          "\"WN(sigma2=1e-4)+RW(gamma2=1e-9)\"");
  m.set_rate_hz(rate_hz);
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  const std::span<double> x(out.mutable_data(), static_cast<std::size_t>(n));
  {
    py::gil_scoped_release unlocked;
    // `latent simulate --seed S` draws its first (only) column from stream 0 of S: the same
    // series, bit for bit (python/tests/test_process.py checks it against the CLI).
    m.simulate(Rng(seed, 0)(), x);
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]))
        throw InvalidArgument("model '" + truncate_for_message(m.to_string()) +
                              "': the simulation overflows double precision at sample " +
                              std::to_string(i) + " of " + std::to_string(x.size()) + " (" +
                              format_number(x[i]) +
                              "); expected parameters whose simulated values stay finite");
  }
  return out;
}

}  // namespace

void bind_process(py::module_& m) {
  py::class_<process::Model>(m, "Model")
      .def(py::init(&parse_model), py::arg("text"), py::arg("rate") = 1.0)
      .def("__str__", &process::Model::to_string)
      .def("__repr__", &model_repr)
      .def("__len__", &process::Model::size)
      .def_property("rate", &process::Model::rate_hz,
                    [](process::Model& self, double f) {
                      require_valid_rate(f, "rate");
                      self.set_rate_hz(f);
                    })
      .def_property_readonly("values",
                             [](const process::Model& self) {
                               if (!self.has_values()) return py::array_t<double>(0);
                               return to_numpy(self.values());
                             })
      .def_property_readonly("has_values", &process::Model::has_values)
      .def_property_readonly("parameter_names", &process::Model::parameter_names)
      .def_property_readonly("components",
                             [](const process::Model& self) {
                               std::vector<std::string> codes;
                               for (std::size_t k = 0; k < self.size(); ++k)
                                 codes.emplace_back(self[k].code());
                               return codes;
                             })
      .def(
          "with_values",
          [](const process::Model& self, const Eigen::VectorXd& theta) {
            if (static_cast<std::size_t>(theta.size()) != self.parameter_count())
              throw InvalidArgument("values: " + std::to_string(theta.size()) +
                                    " numbers for model '" +
                                    truncate_for_message(self.to_string()) + "' with " +
                                    std::to_string(self.parameter_count()) + " parameters");
            process::Model out(self);
            out.set_values(theta);
            return out;
          },
          py::arg("values"))
      .def("__eq__",
           [](const process::Model& a, const process::Model& b) {
             return a.to_string() == b.to_string() && a.rate_hz() == b.rate_hz();
           })
      .def("__eq__", [](const process::Model&, const py::object&) { return false; })
      .def("__copy__", [](const process::Model& self) { return process::Model(self); })
      .def("__deepcopy__",
           [](const process::Model& self, py::dict) { return process::Model(self); })
      .def(py::pickle(
          [](const process::Model& self) {
            return py::make_tuple(self.to_string(), self.rate_hz());
          },
          [](const py::tuple& t) {
            return parse_model(t[0].cast<std::string>(), t[1].cast<double>());
          }));
  m.def("simulate", &simulate, py::arg("model"), py::arg("n"), py::arg("rate"), py::arg("seed"));
}

}  // namespace latent::python
