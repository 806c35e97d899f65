// criterion: Schroeder's rotational fidelity figures of the config's
// conditions, as `cybercue criterion --json`.
#include <pybind11/pybind11.h>

#include "common.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/fidelity/schroeder.h"

namespace cybercue::python {
namespace {

// {"conditions": [{name, K, omega, gain, phase_deg, region}]}: `criterion
// --json` with full doubles (the CLI prints 10 significant digits, and
// "inf" for an infinite omega where Python gets float('inf')).
py::dict Criterion(const py::object& config) {
  const auto cfg = ConfigArg(config);
  const auto crit = config::LoadSchroederCriterion(cfg.criterion_file);
  py::list conds;
  for (const auto& c : cfg.conditions) {
    const auto p = fidelity::Evaluate(crit, c);
    py::dict d;
    d["name"] = c.name;
    d["K"] = c.K;
    d["omega"] = c.omega;
    d["gain"] = p.gain;
    d["phase_deg"] = p.phase_deg;
    d["region"] = p.region;
    conds.append(d);
  }
  py::dict out;
  out["conditions"] = conds;
  out["frequency"] = crit.frequency;
  out["criterion_file"] = cfg.criterion_file;
  return out;
}

}  // namespace

void ExposeFidelity(py::module_& m) {
  m.def("criterion", &Criterion, py::arg("config") = py::none(),
        "Schroeder's rotational fidelity figures per condition, as `cybercue criterion --json`:\n"
        "{'conditions': [{name, K, omega, gain, phase_deg, region}], 'frequency', 'criterion_file'}.");
}

}  // namespace cybercue::python
