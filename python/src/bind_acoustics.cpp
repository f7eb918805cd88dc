// vtrecon.acoustics(area_function): the 1D transmission-line model of `vtrecon acoustics` on a result's area
// function (the dict Result.area_function returns, or a CSV path / result folder): formants and transfer function.
#include <pybind11/complex.h>

#include "convert.hpp"
#include <vtrecon/acoustics/analyse_tract.hpp>
#include <vtrecon/acoustics/area_function.hpp>
#include <vtrecon/error.hpp>

namespace vtrecon::python {
namespace {

// Leaked rows are left out, as read_area_function_csv does with area_function.csv.
acoustics::AreaFunction from_columns(const py::dict& d) {
  for (const char* key : {"s_mm", "area_mm2"})
    if (!d.contains(key)) throw InputError(std::string("acoustics(): the area function has no '") + key + "' column");
  const Eigen::VectorXd s = d["s_mm"].cast<Eigen::VectorXd>(), a = d["area_mm2"].cast<Eigen::VectorXd>();
  const Eigen::VectorXd p = d.contains("perimeter_mm") ? d["perimeter_mm"].cast<Eigen::VectorXd>() : Eigen::VectorXd();
  const Eigen::VectorXi leaked = d.contains("leaked") ? d["leaked"].cast<Eigen::VectorXi>() : Eigen::VectorXi();
  if (a.size() != s.size() || (p.size() && p.size() != s.size()) || (leaked.size() && leaked.size() != s.size()))
    throw InputError("acoustics(): the area function's columns have different lengths");
  std::vector<double> sv, av, pv;
  int dropped = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (leaked.size() && leaked[i] != 0) {
      ++dropped;
      continue;
    }
    sv.push_back(s[i]);
    av.push_back(a[i]);
    if (p.size()) pv.push_back(p[i]);
  }
  acoustics::AreaFunction af = acoustics::sections_to_area_function(sv, av, pv, "area_function");
  af.dropped_sections = dropped;
  return af;
}

}  // namespace

void bind_acoustics(py::module_& m) {
  m.def("acoustics",
        [](const py::object& area_function, double df_Hz) {
          acoustics::AreaFunction af = py::isinstance<py::dict>(area_function)
                                           ? from_columns(area_function.cast<py::dict>())
                                           : acoustics::load_area_function(py::str(area_function).cast<std::string>());
          acoustics::AcousticsOptions o;
          o.synthesize = false;
          o.plot = false;
          o.tf_df = df_Hz;
          acoustics::AcousticsResult r;
          {
            py::gil_scoped_release nogil;
            r = acoustics::analyse_tract(af, o);
          }
          const auto& tf = r.transfer_function;
          const Eigen::Index n = static_cast<Eigen::Index>(tf.frequency.size());
          Eigen::VectorXd f(n);
          Eigen::VectorXcd u(n), p(n);
          for (Eigen::Index i = 0; i < n; ++i) {
            f[i] = tf.frequency[static_cast<size_t>(i)];
            u[i] = tf.response[static_cast<size_t>(i)].u_lips;
            p[i] = tf.response[static_cast<size_t>(i)].p_radiated;
          }
          py::dict d = to_python(acoustics::formants_to_json(r, o));
          d["frequency_Hz"] = f;
          d["u_lips"] = u;
          d["p_radiated"] = p;
          return d;
        },
        py::arg("area_function"), py::arg("df_Hz") = 5.0,
        "Formants (F1.., B1.., as formants.json) and the transfer function (frequency_Hz, complex u_lips = "
        "U_lips/U_glottis, p_radiated in Pa s/m^3) of an area function: Result.area_function, a CSV path, or a "
        "result folder holding area_function.csv.");
}

}  // namespace vtrecon::python
