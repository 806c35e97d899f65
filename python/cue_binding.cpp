#include "cue_binding.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/cueing/cue.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/error.h"
#include "cybercue/washout/lti_filter.h"

namespace py = pybind11;

namespace cybercue::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::vector<double> ToVector(const py::handle& o, const std::string& key) {
  Array a;
  try {
    a = o.cast<Array>();
  } catch (const py::cast_error&) {
    throw InputError("motion: key '" + key + "': expected an array of numbers");
  }
  if (a.ndim() != 1) throw InputError("motion: key '" + key + "': expected a 1-D array");
  return {a.data(), a.data() + a.size()};
}

cueing::MotionSeries MotionArg(const py::object& motion) {
  if (py::isinstance<py::dict>(motion)) {
    const auto d = motion.cast<py::dict>();
    cueing::MotionSeries m;
    m.source = "motion";
    auto take = [&](const char* k, std::vector<double>* out, bool required) {
      if (!d.contains(k)) {
        if (required) throw InputError(std::string("motion: missing key '") + k + "'");
        return;
      }
      *out = ToVector(d[k], k);
    };
    take("t", &m.t, true);
    take("fx", &m.fx, true);
    take("fy", &m.fy, true);
    take("fz", &m.fz, true);
    take("p", &m.p, true);
    take("q", &m.q, true);
    take("r", &m.r, true);
    const bool att = d.contains("phi") || d.contains("theta") || d.contains("psi");
    take("phi", &m.phi, att);
    take("theta", &m.theta, att);
    take("psi", &m.psi, att);
    return m;
  }
  if (py::isinstance<py::str>(motion) || py::hasattr(motion, "__fspath__")) {
    const std::string f = py::str(py::module_::import("os").attr("fspath")(motion));
    return cueing::ReadMotionCsv(f);
  }
  throw InputError(
      "motion: expected a motion CSV file or a dict of arrays (t, fx, fy, fz, p, q, r[, phi, theta, psi])");
}

}  // namespace

void BindCue(py::module_& m, CueArgs args) {
  auto a = std::make_shared<CueArgs>(std::move(args));
  m.def(
      "cue",
      [a](const py::object& motion, const py::object& washout, const py::object& platform, bool actuator,
          const std::string& hold, const std::optional<std::string>& specific_force, const std::optional<double>& rate,
          const py::object& perception) {
        cueing::CueOptions opt;
        if (!washout::ParseHold(hold, &opt.hold)) throw InputError("hold: '" + hold + "' is not linear or zoh");
        if (specific_force && !cueing::ParseSpecificForce(*specific_force, &opt.specific_force))
          throw InputError("specific_force: '" + *specific_force + "' is not total or incremental");
        if (rate && !(std::isfinite(*rate) && *rate > 0.0)) throw InputError("rate: must be a finite rate > 0 (Hz)");
        opt.rate_hz = rate.value_or(0.0);
        opt.actuator = actuator;
        auto [pcfg, plabel] = a->platform(platform);
        if (washout.is_none()) throw InputError("washout: expected a chain name of config/washout/ or a file");
        auto [chain, wlabel] = a->washout(washout);
        const std::string pfile = perception.is_none()
                                      ? a->config_dir() + "/perception/telban-cardullo-2005.yaml"
                                      : std::string(py::str(py::module_::import("os").attr("fspath")(perception)));
        opt.perception = cueing::LoadPerceptionFile(pfile);
        opt.washout_label = wlabel;
        opt.platform_label = plabel;
        const auto series = MotionArg(motion);
        cueing::CueResult res;
        {
          py::gil_scoped_release release;
          res = cueing::Cue(series, chain, pcfg, opt);
        }
        py::dict out;
        for (size_t c = 0; c < res.table.names.size(); ++c) {
          const auto& v = res.table.columns[c];
          Array arr(static_cast<py::ssize_t>(v.size()));
          std::copy(v.begin(), v.end(), arr.mutable_data());
          out[py::str(res.table.names[c])] = arr;
        }
        out["metrics"] = py::module_::import("json").attr("loads")(cueing::CueJsonText(res));
        return out;
      },
      py::arg("motion"), py::arg("washout") = py::none(), py::arg("platform") = py::none(), py::arg("actuator") = true,
      py::arg("hold") = "linear", py::arg("specific_force") = py::none(), py::arg("rate") = py::none(),
      py::arg("perception") = py::none(),
      "cue(motion, washout=..., platform=None, actuator=True, hold='linear', specific_force=None, rate=None,\n"
      "    perception=None) -> dict\n"
      "Aircraft motion through the complete chain, as `cybercue cue` (docs/cueing.md): washout, limiter, IK,\n"
      "actuator model (actuator=False: setpoints), FK, the simulator pilot's cue and the perceived motion.\n"
      "motion: a motion CSV or a dict of 1-D arrays t (s, uniform), fx fy fz (m/s^2), p q r (rad/s)\n"
      "[, phi theta psi (rad)]. specific_force: 'total' (fz ~ -9.81 level) or 'incremental'; required unless\n"
      "the file's header says '# specific_force: ...'. Returns cue.csv's columns as numpy arrays (the CLI's\n"
      "numbers exactly) and 'metrics', cue.json as a dict.");
}

}  // namespace cybercue::python
