// identify and frf: the pilot-model identifier and the describing-function
// estimates on runs given as run files or dicts of arrays, as
// `cybercue identify` and `cybercue frf`.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "config_objects.h"
#include "cybercue/error.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/ident/runs.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/units.h"

namespace cybercue::python {
namespace {

// A run given as a dict of arrays in the run file's units (what simulate and
// replay return): converted to rad as io::ReadRunCsv converts a file.
io::RunData RunFromDict(const py::dict& d, const std::string& name) {
  io::RunData r;
  r.name = name;
  size_t n = 0;
  auto column = [&](const char* key, std::vector<double>& out, bool deg) {
    if (!d.contains(key)) return;
    const Array a = Array::ensure(d[key]);
    if (!a || a.ndim() != 1) throw InputError(name + ": column '" + key + "' is not a 1-D array of numbers");
    out.assign(a.data(), a.data() + a.size());
    for (size_t i = 0; i < out.size(); ++i) {
      if (!std::isfinite(out[i]))
        throw InputError(name + ": column '" + key + "', row " + std::to_string(i) + " is not finite");
      if (deg) out[i] *= kDegToRad;
    }
    if (std::string(key) == "t")
      n = out.size();
    else if (out.size() != n)
      throw InputError(name + ": column '" + key + "' has " + std::to_string(out.size()) + " rows, 't' has " +
                       std::to_string(n));
  };
  if (!d.contains("t")) throw InputError(name + ": missing column 't'");
  column("t", r.t, false);
  column("ft", r.ft, true);
  column("fd", r.fd, true);
  column("phi", r.phi, true);
  column("e", r.e, true);
  column("phi_w", r.phi_w, true);
  column("u", r.u, true);
  return r;
}

// runs: one run or a list of runs; a run is a run file path or a dict of
// arrays. Dicts are converted with the GIL; files are read by Read(),
// which needs no GIL.
struct RunsArg {
  std::vector<io::RunData> arrays;
  std::vector<std::string> files;
  std::vector<int> slot;  // index into arrays, or -1 - index into files
  std::vector<io::RunData> Read() const {
    std::vector<io::RunData> all;
    for (int s : slot)
      all.push_back(s >= 0 ? arrays[static_cast<size_t>(s)] : io::ReadRunCsv(files[static_cast<size_t>(-1 - s)]));
    return all;
  }
};
RunsArg GatherRuns(const py::object& runs_arg) {
  py::list items;
  if (py::isinstance<py::dict>(runs_arg) || IsPathLike(runs_arg))
    items.append(runs_arg);
  else
    items = py::list(runs_arg);
  if (items.empty()) throw InputError("runs: no runs given");
  RunsArg r;
  for (size_t i = 0; i < items.size(); ++i) {
    const py::object it = items[i];
    if (py::isinstance<py::dict>(it)) {
      r.slot.push_back(static_cast<int>(r.arrays.size()));
      r.arrays.push_back(RunFromDict(it.cast<py::dict>(), "runs[" + std::to_string(i) + "]"));
    } else if (IsPathLike(it)) {
      r.slot.push_back(-1 - static_cast<int>(r.files.size()));
      r.files.push_back(PathArg(it));
    } else {
      throw InputError("runs[" + std::to_string(i) + "]: expected a run file path or a dict of arrays");
    }
  }
  return r;
}

// NLopt's random generator is process-global (ident/identifier.h): one
// identification at a time keeps results reproducible across threads.
std::mutex identify_mutex;

py::dict Identify(const py::object& runs_arg, const std::optional<std::string>& model,
                  std::optional<double> window_start, const py::object& config, uint64_t seed, int noise_ar) {
  // The options as `cybercue identify` builds them (apps/cybercue/identify.cpp).
  ident::Options o;
  const std::string m = model.value_or("");
  o.model = m.empty() ? ident::ModelKind::kAuto : ident::ParseModelKind(m);
  if (o.model == ident::ModelKind::kAuto && !m.empty()) throw InputError("model: expected multimodal or visual");
  const config::TaskConfig cfg = ConfigArg(config);
  if (window_start && !(*window_start >= 0)) throw InputError("window_start: expected a time >= 0 s");
  o.window_start_explicit = window_start.has_value();
  o.window_start = window_start ? *window_start : cfg.task.duration - cfg.task.window;
  o.run_ticks = static_cast<long>(cfg.task.ticks());
  ident::ApplyTaskForcing(&o, cfg.task);
  o.seed = seed;
  if (noise_ar < 0 || noise_ar > 10) throw InputError("noise_ar: expected 0..10");
  o.noise_ar_order = noise_ar;

  const RunsArg runs = GatherRuns(runs_arg);
  std::string json;
  {
    py::gil_scoped_release free;
    const std::vector<io::RunData> all = runs.Read();
    std::lock_guard<std::mutex> lock(identify_mutex);
    ident::ApplyRecordWindow(&o, ident::ToRunSignals(all), cfg.task);  // a run of the window alone, as the CLI
    const ident::Data data = ident::PrepareData(ident::ToRunSignals(all), o);
    json = ident::ToJson(ident::Identify(data, o));
  }
  return py::module_::import("json").attr("loads")(json);
}

// `cybercue frf RUN... [--config] [--pilot] [--window-start]` as arrays: the
// same path (ident::TaskFrf: the config's forcing table, the run's last
// measurement window unless window_start), full doubles (the CLI's CSV has
// 10 significant digits).
py::dict Frf(const py::object& runs_arg, const py::object& pilot_arg, std::optional<double> window_start,
             const py::object& config) {
  const RunsArg runs = GatherRuns(runs_arg);
  const auto cfg = ConfigArg(config);
  std::optional<Pilot> model;
  if (!pilot_arg.is_none())
    model = py::isinstance<Pilot>(pilot_arg) ? pilot_arg.cast<const Pilot&>() : *LoadPilot(pilot_arg);
  std::vector<ident::FrfPoint> pts;
  {
    py::gil_scoped_release free;
    pts = ident::TaskFrf(ident::ToRunSignals(runs.Read()), cfg.task, window_start);
  }
  using C = std::complex<double>;
  const auto n = static_cast<py::ssize_t>(pts.size());
  Array omega(n);
  py::array_t<bool> target(n);
  py::array_t<C> hpv(n), hpm(n), mhpv(n), mhpm(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (py::ssize_t i = 0; i < n; ++i) {
    const auto& p = pts[static_cast<size_t>(i)];
    omega.mutable_data()[i] = p.omega;
    target.mutable_data()[i] = p.target;
    hpv.mutable_data()[i] = p.hpv;
    hpm.mutable_data()[i] = p.hpm;
    if (model) {
      // As FrfCsv: the model's Hpm is NaN for a model without motion.
      mhpv.mutable_data()[i] = pilot::Hpv(model->p, p.omega);
      mhpm.mutable_data()[i] = model->p.K_m != 0.0 ? pilot::Hpm(model->p, p.omega) : C(nan, nan);
    }
  }
  py::dict out;
  out["omega"] = omega;
  out["target"] = target;
  out["hpv"] = hpv;
  out["hpm"] = hpm;
  if (model) {
    out["model_hpv"] = mhpv;
    out["model_hpm"] = mhpm;
  }
  return out;
}

}  // namespace

void ExposeIdent(py::module_& m) {
  m.def("identify", &Identify, py::arg("runs"), py::arg("model") = py::none(), py::arg("window_start") = py::none(),
        py::arg("config") = py::none(), py::arg("seed") = 1, py::arg("noise_ar") = 1,
        "Identify the pilot model, as `cybercue identify RUN... --out result.json`.\n\n"
        "runs: run CSV paths and/or dicts of arrays as simulate() returns (columns t, ft, fd, phi,\n"
        "e, phi_w, u in the run file's units), averaged sample by sample; model: 'multimodal',\n"
        "'visual' or None (auto); window_start (s), config, seed, noise_ar as the CLI's options.\n"
        "Returns the result JSON's keys and values as a dict.");
  m.def("frf", &Frf, py::arg("runs"), py::arg("pilot") = py::none(), py::arg("window_start") = py::none(),
        py::arg("config") = py::none(),
        "Describing-function estimates of Hpv and Hpm at the forcing frequencies, as `cybercue frf`.\n\n"
        "runs: as identify() (averaged); window_start: s (None: the run's last measurement window,\n"
        "as the CLI); config: a Config or file giving the forcing frequencies and the window (None:\n"
        "the shipped config); pilot: a Pilot, an\n"
        "identify() result or a file, whose model is added. Returns {'omega' (rad/s), 'target'\n"
        "(bool: a target frequency, else a disturbance one), 'hpv', 'hpm' (complex; NaN where not\n"
        "estimable, hpm without motion)} and, with pilot, 'model_hpv', 'model_hpm'.");
}

}  // namespace cybercue::python
