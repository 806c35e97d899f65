#include "config_objects.h"

#include <pybind11/stl.h>

#include <algorithm>
#include <cstdlib>

#include "cybercue/aircraft/aircraft_model.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/mpc/mpc.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"

namespace cybercue::python {
namespace {
constexpr std::array<const char*, 6> kShapedInputs = {"fx", "fy", "fz", "p", "q", "r"};
}  // namespace

// "" for None, else str(os.fspath(x)): paths may be str or pathlib.Path.
std::string PathArg(const py::object& o) {
  if (o.is_none()) return {};
  return py::str(py::module_::import("os").attr("fspath")(o));
}

// ---- The shipped config directory ------------------------------------------
// $CYBERCUE_CONFIG_DIR if set; else the config/ folder an installed wheel
// carries (python/cybercue/__init__.py sets it once at import, before any
// call); else config::DefaultConfigDir(), the source tree the build was
// configured from. Every default file of the module is taken from here.
std::string bundled_config_dir;

std::string ConfigDir() {
  if (const char* env = std::getenv("CYBERCUE_CONFIG_DIR"); env && *env) return env;
  if (!bundled_config_dir.empty()) return bundled_config_dir;
  return config::DefaultConfigDir();
}
std::string DefaultExperimentFile() { return ConfigDir() + "/roll-tracking.yaml"; }
std::string DefaultPlatformFile() { return ConfigDir() + "/platform/simona.yaml"; }

bool IsPathLike(const py::handle& o) { return py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__"); }

std::shared_ptr<Config> LoadConfig(const py::object& path) {
  const std::string f = PathArg(path);
  return std::make_shared<Config>(Config{config::LoadTaskConfig(f.empty() ? DefaultExperimentFile() : f)});
}
std::shared_ptr<Platform> LoadPlatform(const py::object& path) {
  std::string f = PathArg(path);
  if (f.empty()) f = DefaultPlatformFile();
  return std::make_shared<Platform>(Platform{config::LoadPlatformConfig(f), f});
}
std::string WashoutFile(const std::string& s) {
  const bool path = s.find('/') != std::string::npos || s.ends_with(".yaml") || s.ends_with(".yml");
  return path ? s : ConfigDir() + "/washout/" + s + ".yaml";
}
std::shared_ptr<Washout> LoadWashout(const py::object& name_or_path) {
  if (name_or_path.is_none()) throw InputError("washout: expected a chain name of config/washout/ or a file");
  const std::string f = WashoutFile(PathArg(name_or_path));
  return std::make_shared<Washout>(Washout{config::LoadChainSpec(f), f});
}
// A dict is read as its JSON text (JSON is YAML; json.dumps writes shortest
// round-trip floats, so the values are exact), in either form.
std::shared_ptr<Pilot> LoadPilot(const py::object& o) {
  if (py::isinstance<py::dict>(o)) {
    const std::string text = py::str(py::module_::import("json").attr("dumps")(o));
    return std::make_shared<Pilot>(Pilot{config::ParsePilotText(text, "pilot"), {}});
  }
  if (!IsPathLike(o))
    throw InputError("pilot: expected a pilot YAML or identify result file, or a dict of either form");
  const std::string f = PathArg(o);
  return std::make_shared<Pilot>(Pilot{config::LoadPilotFile(f), f});
}

py::array_t<double> Vec(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
py::array_t<double> Vec3(const Eigen::Vector3d& v) { return Vec({v[0], v[1], v[2]}); }
py::array_t<double> Joints(const std::array<Eigen::Vector3d, 6>& j) {
  py::array_t<double> a({py::ssize_t{6}, py::ssize_t{3}});
  for (int i = 0; i < 6; ++i)
    for (int k = 0; k < 3; ++k) a.mutable_at(i, k) = j[static_cast<size_t>(i)][k];
  return a;
}
py::dict MultisineDict(const signal::Multisine& s) {
  py::dict d;
  d["omega"] = Vec(s.omega);
  d["amplitude"] = Vec(s.amplitude);
  d["phase"] = Vec(s.phase);
  return d;
}
py::dict ConditionDict(const washout::Condition& c) {
  py::dict d;
  d["name"] = c.name;
  d["K"] = c.K;
  d["omega"] = c.omega;
  return d;
}
const char* BlockTypeName(washout::BlockSpec::Type t) {
  using T = washout::BlockSpec::Type;
  switch (t) {
    case T::kGain:
      return "gain";
    case T::kHighPass:
      return "high_pass";
    case T::kLowPass:
      return "low_pass";
    case T::kIntegrator:
      return "integrator";
    case T::kRateLimit:
      return "rate_limit";
    case T::kMagnitudeLimit:
      return "magnitude_limit";
  }
  return "?";
}
// A block with the parameters its type has (chain.h's YAML keys).
py::dict BlockDict(const washout::BlockSpec& b) {
  using T = washout::BlockSpec::Type;
  py::dict d;
  d["type"] = BlockTypeName(b.type);
  switch (b.type) {
    case T::kGain:
      d["k"] = b.k;
      break;
    case T::kHighPass:
    case T::kLowPass:
      d["order"] = b.order;
      d["omega"] = b.omega;
      d["zeta"] = b.zeta;
      if (b.type == T::kHighPass) d["omega_b"] = b.omega_b;
      d["k"] = b.k;
      break;
    case T::kIntegrator:
      break;
    case T::kRateLimit:
      d["rate"] = b.rate;
      break;
    case T::kMagnitudeLimit:
      d["limit"] = b.limit;
      break;
  }
  return d;
}

namespace {

void BindConfig(py::module_& m) {
  py::class_<Config, std::shared_ptr<Config>>(
      m, "Config",
      "A task file (config/roll-tracking.yaml form), read-only, SI units. Config(path=None)\n"
      "or load_config(path=None); None: the shipped file. Accepted as config= wherever a file is.")
      .def(py::init(&LoadConfig), py::arg("path") = py::none())
      .def_property_readonly(
          "file", [](const Config& c) { return c.cfg.file; }, "The file it was read from.")
      .def_property_readonly(
          "dt", [](const Config& c) { return c.cfg.task.dt; }, "Tick period, s (1/sample_rate_hz).")
      .def_property_readonly(
          "sample_rate_hz", [](const Config& c) { return 1.0 / c.cfg.task.dt; }, "Tick rate, Hz.")
      .def_property_readonly(
          "duration", [](const Config& c) { return c.cfg.task.duration; }, "Run length, s.")
      .def_property_readonly(
          "window", [](const Config& c) { return c.cfg.task.window; }, "Measurement window at the end of the run, s.")
      .def_property_readonly(
          "ticks", [](const Config& c) { return c.cfg.task.ticks(); }, "Ticks per run.")
      .def_property_readonly(
          "stick_gain", [](const Config& c) { return c.cfg.task.stick_gain; }, "Ks: aircraft input = Ks u + fd_u.")
      .def_property_readonly(
          "target", [](const Config& c) { return MultisineDict(c.cfg.task.target); },
          "Target forcing ft: {'omega' (rad/s), 'amplitude' (rad), 'phase' (rad)} arrays.")
      .def_property_readonly(
          "disturbance", [](const Config& c) { return MultisineDict(c.cfg.task.disturbance); },
          "Disturbance fd (roll-equivalent), as target.")
      .def_property_readonly(
          "aircraft",
          [](const Config& c) {
            const auto& t = c.cfg.task;
            py::dict integ;
            integ["method"] = aircraft::ToString(t.integrator.kind);
            integ["rtol"] = t.integrator.rtol;
            integ["atol"] = t.integrator.atol;
            integ["order"] = t.integrator.order;
            py::dict d;
            d["num"] = Vec(t.aircraft_tf.num);
            d["den"] = Vec(t.aircraft_tf.den);
            d["integrator"] = integ;
            return d;
          },
          "Aircraft phi(s)/v(s), rad per input unit: {'num', 'den' (descending powers of s), 'integrator'}.")
      .def_property_readonly(
          "conditions",
          [](const Config& c) {
            py::list l;
            for (const auto& k : c.cfg.conditions) l.append(ConditionDict(k));
            return l;
          },
          "Motion conditions [{'name', 'K' (-), 'omega' (rad/s, inf: no motion)}].")
      .def(
          "condition",
          [](const Config& c, const std::string& name) { return ConditionDict(config::ResolveCondition(c.cfg, name)); },
          py::arg("name"), "A configured condition by name, or a k<K>-w<omega> pair, as --condition.")
      .def(
          "pilot_file",
          [](const Config& c, const std::string& name) {
            return config::DefaultPilotFile(c.cfg, config::ResolveCondition(c.cfg, name));
          },
          py::arg("condition"), "The pilot file this config flies for a condition.")
      .def_property_readonly("criterion_file", [](const Config& c) { return c.cfg.criterion_file; })
      .def_property_readonly(
          "pilot_files", [](const Config& c) { return c.cfg.pilot_files; },
          "{condition name or 'motion'/'no-motion': pilot file}.")
      .def_property_readonly("platform_file",
                             [](const Config& c) -> py::object {
                               if (c.cfg.platform_file.empty()) return py::none();
                               return py::str(c.cfg.platform_file);
                             })
      .def("__repr__", [](const Config& c) { return "cybercue.Config('" + c.cfg.file + "')"; });
}

void BindPlatform(py::module_& m) {
  py::class_<Platform, std::shared_ptr<Platform>>(
      m, "Platform",
      "A platform file (config/platform/simona.yaml form), read-only, SI units. Platform(path=None)\n"
      "or load_platform(path=None). Accepted as platform= wherever a file is.")
      .def(py::init(&LoadPlatform), py::arg("path") = py::none())
      .def_property_readonly("file", [](const Platform& p) { return p.file; })
      .def_property_readonly(
          "base_joints", [](const Platform& p) { return Joints(p.cfg.geometry.base_joints); },
          "(6, 3) lower joints, m, base frame (z down).")
      .def_property_readonly(
          "platform_joints", [](const Platform& p) { return Joints(p.cfg.geometry.platform_joints); },
          "(6, 3) upper joints, m, platform frame.")
      .def_property_readonly(
          "neutral_height", [](const Platform& p) { return p.cfg.geometry.neutral_height; }, "m.")
      .def_property_readonly(
          "leg_min", [](const Platform& p) { return p.cfg.geometry.leg_min; }, "m.")
      .def_property_readonly(
          "leg_max", [](const Platform& p) { return p.cfg.geometry.leg_max; }, "m.")
      .def_property_readonly(
          "leg_speed_max", [](const Platform& p) { return p.cfg.geometry.leg_speed_max; }, "m/s.")
      .def_property_readonly(
          "limiter",
          [](const Platform& p) {
            py::dict d;
            d["knee"] = p.cfg.limiter.knee;
            return d;
          },
          "{'knee' (-)}: smooth limiting starts at this fraction of the stroke and of leg_speed_max.")
      .def_property_readonly(
          "engage",
          [](const Platform& p) {
            py::dict d;
            d["leg_speed"] = p.cfg.ramp.leg_speed;
            d["min_duration_s"] = p.cfg.ramp.min_duration_s;
            return d;
          },
          "Engage/park ramps: {'leg_speed' (m/s), 'min_duration_s' (s)}.")
      .def_property_readonly(
          "motion_model",
          [](const Platform& p) {
            py::dict d;
            d["enabled"] = p.cfg.motion_model.enabled;
            d["bandwidth_hz"] = p.cfg.motion_model.bandwidth_hz;
            d["damping"] = p.cfg.motion_model.damping;
            d["delay_s"] = p.cfg.motion_model.delay_s;
            return d;
          },
          "Actuator model: {'enabled', 'bandwidth_hz' (Hz), 'damping' (-), 'delay_s' (s)}.")
      .def("__repr__", [](const Platform& p) { return "cybercue.Platform('" + p.file + "')"; });
}

void BindWashout(py::module_& m) {
  py::class_<Washout, std::shared_ptr<Washout>>(
      m, "Washout",
      "A washout chain file (config/washout/*.yaml form), read-only, SI units. Washout(name_or_path)\n"
      "or load_washout(name_or_path): a name such as 'classical' is a shipped config/washout/ file.\n"
      "Accepted as washout= by simulate and replay.")
      .def(py::init(&LoadWashout), py::arg("name_or_path"))
      .def_property_readonly("file", [](const Washout& w) { return w.file; })
      .def_property_readonly(
          "type",
          [](const Washout& w) -> std::string {
            if (!w.spec.stage) return "channels";
            return dynamic_cast<const mpc::MpcFactory*>(w.spec.stage.get()) ? "mpc" : "stage";
          },
          "The chain file's `type`: 'channels' (blocks per channel) or 'mpc' (the predictive planner,\n"
          "docs/cueing-mpc.md; channels, scale and limit then unused).")
      .def_property_readonly(
          "channels",
          [](const Washout& w) {
            py::list l;
            for (const auto& ch : w.spec.channels) {
              py::dict d;
              d["name"] = ch.name;
              d["input"] = washout::InputName(ch.input);
              d["output"] = washout::OutputName(ch.output);
              py::list blocks;
              for (const auto& b : ch.blocks) blocks.append(BlockDict(b));
              d["blocks"] = blocks;
              l.append(d);
            }
            return l;
          },
          "[{'name', 'input', 'output', 'blocks': [{'type', parameters...}]}], rad/s and SI as chain.h.")
      .def_property_readonly(
          "scale",
          [](const Washout& w) {
            py::dict d;
            for (size_t i = 0; i < 6; ++i) d[kShapedInputs[i]] = w.spec.shaping.scale[i];
            return d;
          },
          "{fx, fy, fz, p, q, r: scale (-)}.")
      .def_property_readonly(
          "limit",
          [](const Washout& w) {
            py::dict d;
            for (size_t i = 0; i < 6; ++i) d[kShapedInputs[i]] = w.spec.shaping.limit[i];
            return d;
          },
          "{fx, fy, fz (m/s^2), p, q, r (rad/s): limit}; inf where none.")
      .def_property_readonly(
          "aircraft_point", [](const Washout& w) { return Vec3(w.spec.aircraft_point); },
          "Pilot reference point from the aircraft c.g., m, body axes.")
      .def_property_readonly(
          "cabin_point", [](const Washout& w) { return Vec3(w.spec.cabin_point); },
          "The same point from the platform origin, m, platform frame.")
      .def("__repr__", [](const Washout& w) { return "cybercue.Washout('" + w.file + "')"; });
}

void BindPilot(py::module_& m) {
  py::class_<Pilot, std::shared_ptr<Pilot>>(
      m, "Pilot",
      "Pilot model parameters (pilot/pilot_model.h), read-only: seconds, rad/s. Pilot(source) or\n"
      "load_pilot(source): a pilot YAML file, an identify result JSON file, or a dict of either form\n"
      "(an identify() result: remnant off). Accepted as pilot= by simulate, loop and frf.")
      .def(py::init(&LoadPilot), py::arg("source"))
      .def_property_readonly(
          "file",
          [](const Pilot& p) -> py::object {
            if (p.file.empty()) return py::none();
            return py::str(p.file);
          },
          "The file it was read from, or None.")
      .def_property_readonly(
          "K_v", [](const Pilot& p) { return p.p.K_v; }, "Visual gain, -.")
      .def_property_readonly(
          "T_L", [](const Pilot& p) { return p.p.T_L; }, "Visual lead, s.")
      .def_property_readonly(
          "tau_v", [](const Pilot& p) { return p.p.tau_v; }, "Visual delay, s.")
      .def_property_readonly(
          "K_m", [](const Pilot& p) { return p.p.K_m; }, "Motion gain, -.")
      .def_property_readonly(
          "tau_m", [](const Pilot& p) { return p.p.tau_m; }, "Motion delay, s.")
      .def_property_readonly(
          "omega_nm", [](const Pilot& p) { return p.p.omega_nm; }, "Neuromuscular frequency, rad/s.")
      .def_property_readonly(
          "zeta_nm", [](const Pilot& p) { return p.p.zeta_nm; }, "Neuromuscular damping, -.")
      .def_property_readonly(
          "K_n", [](const Pilot& p) { return p.p.remnant.K_n; }, "Remnant gain, rad s^0.5 (0: off).")
      .def_property_readonly(
          "T_n", [](const Pilot& p) { return p.p.remnant.T_n; }, "Remnant time constant, s.")
      .def(
          "hpv",
          [](const Pilot& p, const py::object& w) { return Response(w, [&](double x) { return pilot::Hpv(p.p, x); }); },
          py::arg("omega"), "Hpv(j omega) = K_v (1 + T_L s) e^(-tau_v s) Hnm, complex, omega in rad/s (any shape).")
      .def(
          "hpm",
          [](const Pilot& p, const py::object& w) { return Response(w, [&](double x) { return pilot::Hpm(p.p, x); }); },
          py::arg("omega"), "Hpm(j omega) = K_m s^2 Hsc e^(-tau_m s) Hnm, complex, omega in rad/s.")
      .def(
          "to_dict",
          [](const Pilot& p) {
            py::dict rem;
            rem["K_n"] = p.p.remnant.K_n;
            rem["T_n"] = p.p.remnant.T_n;
            py::dict d;
            d["K_v"] = p.p.K_v;
            d["T_L"] = p.p.T_L;
            d["tau_v"] = p.p.tau_v;
            d["K_m"] = p.p.K_m;
            d["tau_m"] = p.p.tau_m;
            d["omega_nm"] = p.p.omega_nm;
            d["zeta_nm"] = p.p.zeta_nm;
            d["remnant"] = rem;
            return d;
          },
          "The pilot YAML's keys as a dict (a pilot= argument that flies the same pilot).")
      .def("__repr__", [](const Pilot& p) {
        return "cybercue.Pilot(K_v=" + io::FormatNumber(p.p.K_v) + ", T_L=" + io::FormatNumber(p.p.T_L) +
               ", tau_v=" + io::FormatNumber(p.p.tau_v) + ", K_m=" + io::FormatNumber(p.p.K_m) +
               ", tau_m=" + io::FormatNumber(p.p.tau_m) + ", omega_nm=" + io::FormatNumber(p.p.omega_nm) +
               ", zeta_nm=" + io::FormatNumber(p.p.zeta_nm) + ", K_n=" + io::FormatNumber(p.p.remnant.K_n) +
               ", T_n=" + io::FormatNumber(p.p.remnant.T_n) + ")";
      });
}

}  // namespace

void BindConfigObjects(py::module_& m) {
  BindConfig(m);
  BindPlatform(m);
  BindWashout(m);
  BindPilot(m);
  m.def("load_config", &LoadConfig, py::arg("path") = py::none(),
        "Config(path): the task file (None: the shipped config/roll-tracking.yaml).");
  m.def("load_platform", &LoadPlatform, py::arg("path") = py::none(),
        "Platform(path): the platform file (None: the shipped config/platform/simona.yaml).");
  m.def("load_washout", &LoadWashout, py::arg("name_or_path"),
        "Washout(name_or_path): a chain file, or the name of a shipped one ('classical', 'eq1-k1-w0.5').");
  m.def("load_pilot", &LoadPilot, py::arg("source"),
        "Pilot(source): a pilot YAML or identify result JSON file, or a dict of either form.");
  m.def("config_dir", &ConfigDir,
        "The folder the default files come from: $CYBERCUE_CONFIG_DIR, else the config/ an installed\n"
        "package carries, else the source tree's config/.");
  m.def("_set_bundled_config_dir", [](const std::string& d) { bundled_config_dir = d; });
}

}  // namespace cybercue::python
