// simulate, replay, read_run and loop: runs of the tracking task (closed by
// the simulated pilot or driven by a recorded stick) as the run file's
// columns, a run file read back, and the pilot-vehicle loop's margins, as
// `cybercue simulate`, `replay` and `loop --json` compute them.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common.h"
#include "config_objects.h"
#include "cybercue/error.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/signal/lti.h"
#include "cybercue/task/run_loop.h"
#include "cybercue/washout/chain.h"
#include "cybercue/units.h"

namespace cybercue::python {
namespace {

// None: no chain (the condition's Eq. (1)).
std::optional<washout::ChainSpec> WashoutArg(const py::object& o) {
  if (o.is_none()) return std::nullopt;
  if (py::isinstance<Washout>(o)) return o.cast<const Washout&>().spec;
  return LoadWashout(o)->spec;
}
// None: the config's pilot for the condition.
Pilot PilotArg(const py::object& o, const config::TaskConfig& cfg, const washout::Condition& c) {
  if (py::isinstance<Pilot>(o)) return o.cast<const Pilot&>();
  if (o.is_none()) {
    const std::string f = config::DefaultPilotFile(cfg, c);
    return Pilot{config::LoadPilotFile(f), f};
  }
  return *LoadPilot(o);
}

// What one run flies, as host::ResolveRun resolves it from files (the same
// loaders in the same order), from files or objects.
host::RunSetup RunArgs(const py::object& config, const std::string& condition, const py::object& platform,
                       const py::object& washout) {
  host::RunSetup r;
  r.cfg = ConfigArg(config);
  r.condition = config::ResolveCondition(r.cfg, condition);
  r.motion.platform = PlatformArg(platform, &r.cfg);
  r.motion.chain = WashoutArg(washout);
  return r;
}

// The rows as the run file's columns (io::WriteRunCsv's units and order).
py::dict RunToDict(const std::vector<task::RunRow>& rows) {
  const auto n = static_cast<py::ssize_t>(rows.size());
  py::dict out;
  std::array<double*, kRunColumns.size() - 1> col{};
  std::vector<Array> arrays;
  for (size_t c = 0; c + 1 < kRunColumns.size(); ++c) {
    arrays.emplace_back(n);
    col[c] = arrays.back().mutable_data();
  }
  py::array_t<bool> limited(n);
  bool* lim = limited.mutable_data();
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    col[0][i] = r.t;
    col[1][i] = r.ft * kRadToDeg;
    col[2][i] = r.fd * kRadToDeg;
    col[3][i] = r.phi * kRadToDeg;
    col[4][i] = r.e * kRadToDeg;
    col[5][i] = r.phi_w * kRadToDeg;
    col[6][i] = r.u * kRadToDeg;
    for (int j = 0; j < 6; ++j) col[7 + j][i] = j < 3 ? r.pose[j] : r.pose[j] * kRadToDeg;
    for (int j = 0; j < 6; ++j) col[13 + j][i] = r.legs[j];
    lim[i] = r.limited;
  }
  for (size_t c = 0; c + 1 < kRunColumns.size(); ++c) out[kRunColumns[c]] = arrays[c];
  out["limited"] = limited;
  return out;
}

py::dict Simulate(const std::string& condition, const py::object& pilot, uint64_t seed, bool remnant,
                  const py::object& config, const py::object& platform, const py::object& washout) {
  // Loaded in the CLI's order (host::ResolveRun, then host::MakePilot), so a
  // bad input reports what the CLI reports.
  const host::RunSetup r = RunArgs(config, condition, platform, washout);
  const Pilot p = PilotArg(pilot, r.cfg, r.condition);
  std::vector<task::RunRow> rows;
  {
    py::gil_scoped_release free;
    pilot::SimulatedPilot sp(p.p, r.cfg.task.dt, seed, remnant);
    task::RollTrackingTask task(r.cfg.task, r.condition, r.motion);
    rows = task::RunOffline(task, sp, r.cfg.task.ticks());
  }
  return RunToDict(rows);
}

// A 1-D stick u in degrees of roll-equivalent, one sample per tick; the CLI's
// checks of a stick file (io::LoadStickCsv) applied to the array.
std::vector<double> StickFromArray(const py::object& stick, long long ticks) {
  const Array a = Array::ensure(stick);
  if (!a) throw InputError("stick: expected a path to a t,u CSV or a 1-D array of u (deg)");
  if (a.ndim() != 1)
    throw InputError("stick: expected a 1-D array of u (deg), got " + std::to_string(a.ndim()) + " dimensions");
  if (a.size() < ticks)
    throw InputError("stick: too short: " + std::to_string(a.size()) + " samples, need " + std::to_string(ticks) +
                     " (one per tick)");
  std::vector<double> u(a.data(), a.data() + ticks);
  for (size_t i = 0; i < u.size(); ++i) {
    if (!std::isfinite(u[i])) throw InputError("stick: sample " + std::to_string(i) + " is not finite");
    u[i] *= kDegToRad;
  }
  return u;
}

py::dict Replay(const std::string& condition, const py::object& stick, const py::object& config,
                const py::object& platform, const py::object& washout) {
  const host::RunSetup r = RunArgs(config, condition, platform, washout);
  const long long n = r.cfg.task.ticks();
  const bool is_path = IsPathLike(stick);
  const std::string stick_file = is_path ? PathArg(stick) : std::string();
  std::vector<double> u;
  if (!is_path) u = StickFromArray(stick, n);
  std::vector<task::RunRow> rows;
  {
    py::gil_scoped_release free;
    if (is_path) u = io::LoadStickCsv(stick_file, r.cfg.task.dt, n);
    task::RollTrackingTask task(r.cfg.task, r.condition, r.motion);
    task::RecordedStick src(std::move(u));
    rows = task::RunOffline(task, src, n);
  }
  return RunToDict(rows);
}

// A run file as written: every column as a float64 array in file order,
// `limited` as bool (as simulate() returns it). Errors as io::ReadRunCsv's.
py::dict ReadRun(const py::object& path) {
  const std::string file = PathArg(path);
  io::CsvTable t;
  {
    py::gil_scoped_release free;
    t = io::ReadRunCsv(file).table;
  }
  py::dict out;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const auto& v = t.columns[c];
    if (t.header[c] == "limited") {
      py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
      for (size_t i = 0; i < v.size(); ++i) a.mutable_data()[i] = v[i] != 0.0;
      out[py::str(t.header[c])] = a;
    } else {
      Array a(static_cast<py::ssize_t>(v.size()));
      std::copy(v.begin(), v.end(), a.mutable_data());
      out[py::str(t.header[c])] = a;
    }
  }
  return out;
}

py::dict MarginsDict(const pilot::LoopMargins& m) {
  py::dict d;
  d["crossover_rad_s"] = m.crossover;
  d["phase_margin_deg"] = m.phase_margin_deg;
  d["phase_crossover_rad_s"] = m.phase_crossover;
  d["gain_margin_db"] = m.gain_margin_db;
  d["crossings_rad_s"] = Vec(m.crossings);
  return d;
}

// `cybercue loop --condition C [--pilot] [--config] [--hold] --json` as a
// dict with full doubles (the CLI prints 6 significant digits and null for
// NaN and inf, which stay NaN and inf here).
py::dict Loop(const std::string& condition, const py::object& pilot_arg, const py::object& config, bool hold) {
  const auto cfg = ConfigArg(config);
  const auto cond = config::ResolveCondition(cfg, condition);
  const Pilot p = PilotArg(pilot_arg, cfg, cond);
  pilot::LoopOptions opt;
  if (hold) opt.hold_dt = cfg.task.dt;
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  pilot::LoopFigures f;
  {
    py::gil_scoped_release free;
    f = pilot::AnalyzeLoop(p.p, hc, cond, opt);
  }
  py::dict d;
  d["condition"] = cond.name;
  d["K"] = cond.K;
  d["omega"] = cond.omega;
  d["pilot"] = p.file.empty() ? py::object(py::none()) : py::object(py::str(p.file));
  d["stick_hold"] = hold;
  d["disturbance"] = MarginsDict(f.disturbance);
  d["target"] = MarginsDict(f.target);
  d["stable"] = f.stable;
  d["rhp_closed_loop_poles"] = f.rhp_closed_loop_poles;
  d["stability_method"] = "nyquist-disturbance-loop-exact-delays";
  return d;
}

}  // namespace

void ExposeSim(py::module_& m) {
  m.def("simulate", &Simulate, py::arg("condition"), py::arg("pilot") = py::none(), py::arg("seed") = 1,
        py::arg("remnant") = true, py::arg("config") = py::none(), py::arg("platform") = py::none(),
        py::arg("washout") = py::none(),
        "The tracking loop closed by the simulated pilot, as `cybercue simulate`.\n\n"
        "condition: a condition name of the config or k<K>-w<omega>; pilot: a Pilot, a pilot YAML or\n"
        "identify result JSON file, or a dict of either form (an identify() result flies its\n"
        "parameters with the remnant off; None: the config's pilot for the condition); seed: remnant\n"
        "seed; remnant: remnant noise on/off; config, platform: a Config / Platform or a file; washout:\n"
        "a Washout, a chain file or a shipped chain's name (None: the shipped defaults, the\n"
        "condition's Eq. (1)). Returns {column: numpy array} with the run file's columns\n"
        "(RUN_COLUMNS) in its units: t in s, angles and u in deg, x,y,z and l1..l6 in m, limited as bool.");
  m.def("replay", &Replay, py::arg("condition"), py::arg("stick"), py::arg("config") = py::none(),
        py::arg("platform") = py::none(), py::arg("washout") = py::none(),
        "The tracking loop driven by a recorded stick, as `cybercue replay`.\n\n"
        "stick: a t,u CSV path, or a 1-D array of u in deg with at least one sample per tick;\n"
        "config, platform, washout as simulate(). Returns the same dict as simulate().");
  m.def("read_run", &ReadRun, py::arg("path"),
        "A run CSV (as simulate/replay/host --csv write it) as {column: numpy array}, every column in\n"
        "file order and units; `limited` as bool. The dict simulate() returns for the same run.");
  m.def("loop", &Loop, py::arg("condition"), py::arg("pilot") = py::none(), py::arg("config") = py::none(),
        py::arg("hold") = false,
        "Crossover frequencies, margins and closed-loop stability, as `cybercue loop --json`.\n\n"
        "pilot: a Pilot, a dict or a file (None: the config's pilot for the condition); hold: add the\n"
        "stick's zero-order hold. Returns {'condition', 'K', 'omega', 'pilot' (file or None),\n"
        "'stick_hold', 'disturbance', 'target', 'stable', 'rhp_closed_loop_poles',\n"
        "'stability_method'}; each loop {'crossover_rad_s', 'phase_margin_deg',\n"
        "'phase_crossover_rad_s', 'gain_margin_db', 'crossings_rad_s'}: NaN where there is no\n"
        "crossover, inf where the phase never reaches -180 deg.");
}

}  // namespace cybercue::python
