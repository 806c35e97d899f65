#include "cybercue/config/task_config.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>

#include "cybercue/io/yaml_reader.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"

namespace cybercue::config {
namespace {

using io::Range;
using io::ResolveRelative;
using io::YamlMap;

signal::Multisine LoadMultisine(YamlMap m, double base_period) {
  const double wm = 2.0 * std::numbers::pi / base_period;
  const auto n = m.Numbers("n", 0, Range::Positive());
  m.Check(!n.empty(), "n", "needs at least one sine");
  for (double v : n) m.Check(v == std::floor(v), "n", "entries must be integers (multiples of 2*pi/base_period)");
  const auto amp = m.Numbers("amplitude_deg", n.size(), Range::NonNegative());
  const auto ph = m.Numbers("phase_rad", n.size());
  m.Finish();
  signal::Multisine s;
  for (size_t k = 0; k < n.size(); ++k) {
    s.omega.push_back(n[k] * wm);
    s.amplitude.push_back(amp[k] * std::numbers::pi / 180.0);
    s.phase.push_back(ph[k]);
  }
  return s;
}

}  // namespace

void LoadForcing(io::YamlMap f, task::TaskParams* t) {
  const double base = f.Number("base_period_s", 81.92, Range::Positive());
  t->target = LoadMultisine(f.Map("target"), base);
  t->disturbance = LoadMultisine(f.Map("disturbance"), base);
  f.Finish();
}

void LoadControlledElement(io::YamlMap a, task::TaskParams* t, const task::TaskParams* base) {
  t->aircraft_tf.num = a.Numbers("num");
  t->aircraft_tf.den = a.Numbers("den");
  try {
    signal::ValidateTransferFunction(t->aircraft_tf);
  } catch (const std::invalid_argument& e) {
    a.Fail("num", e.what());
  }
  // The aircraft model integrates the element's state and gives the motion
  // its rate and acceleration from it (aircraft/aircraft_model.h): a pure
  // gain has none.
  a.Check(t->aircraft_tf.den.size() >= 2, "den",
          "the controlled element needs at least one state (a pure gain K: give K/(T s + 1) with T well "
          "below the forcing's periods, e.g. den [0.01, 1])");
  if (base && !a.Has("integrator")) {
    t->integrator = base->integrator;
  } else {
    YamlMap integ = a.Map("integrator");
    const std::string kind = integ.String("method", "arkode");
    try {
      t->integrator.kind = aircraft::ParseIntegratorKind(kind);
    } catch (const std::invalid_argument& e) {
      integ.Fail("method", e.what());
    }
    t->integrator.rtol = integ.Number("rtol", 1e-10, Range{1e-15, 1e-2});
    t->integrator.atol = integ.Number("atol", 1e-12, Range{1e-18, 1e-2});
    t->integrator.order = static_cast<int>(integ.Integer("order", 0, Range::Closed(0, 8)));
    integ.Finish();
  }
  a.Finish();
}

std::string DefaultConfigDir() {
  if (const char* env = std::getenv("CYBERCUE_CONFIG_DIR"); env && *env) return env;
  // An installed command (cmake --install, the .deb) finds the config it was
  // installed with, <prefix>/share/cybercue/config beside <prefix>/bin; a
  // command in the build tree has none there and uses the source tree's.
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "cybercue" / "config";
    if (std::filesystem::is_regular_file(installed / "roll-tracking.yaml", ec)) return installed.string();
  }
  return CYBERCUE_SOURCE_CONFIG_DIR;
}

std::string DefaultTaskFile() { return DefaultConfigDir() + "/roll-tracking.yaml"; }

task::MotionSetup DefaultMotionSetup() {
  return {config::LoadPlatformConfig(config::DefaultPlatformFile()), std::nullopt};
}

TaskConfig LoadTaskConfig(const std::string& file) {
  TaskConfig cfg;
  cfg.file = file;
  YamlMap root = YamlMap::LoadFile(file);
  auto& t = cfg.task;

  const double rate = root.Number("sample_rate_hz", 100.0, Range::Closed(1.0, 10000.0));
  t.dt = 1.0 / rate;
  t.duration = root.Number("duration_s", 90.0, Range::Positive());
  t.window = root.Number("measurement_window_s", 81.92, Range::Positive());
  root.Check(t.window <= t.duration, "measurement_window_s", "must not exceed duration_s");
  root.Check(std::abs(t.duration / t.dt - std::round(t.duration / t.dt)) < 1e-6, "duration_s",
             "must be a whole number of samples");
  t.stick_gain = root.Number("stick_gain", 1.0);
  {
    const std::string axis = root.String("axis", "roll");
    root.Check(axis == "roll" || axis == "pitch" || axis == "yaw", "axis",
               "expected roll, pitch or yaw, got '" + axis + "'");
    cfg.axis = axis;
  }

  LoadForcing(root.Map("forcing"), &t);
  LoadControlledElement(root.Map("aircraft"), &t, nullptr);
  for (YamlMap c : root.MapList("conditions")) {
    washout::Condition cond;
    cond.name = c.String("name");
    cond.K = c.Number("K", {}, Range::NonNegative());
    cond.omega = c.Number("omega", {}, Range{0.0, std::numeric_limits<double>::infinity(), false, false, true});
    c.Finish();
    for (const auto& other : cfg.conditions)
      if (other.name == cond.name) c.Fail("name", "duplicate condition '" + cond.name + "'");
    cfg.conditions.push_back(cond);
  }
  root.Check(!cfg.conditions.empty(), "conditions", "needs at least one condition");

  cfg.criterion_file = ResolveRelative(root.String("criterion"), file);
  {
    YamlMap p = root.Map("pilots");
    for (const auto& key : p.Keys()) cfg.pilot_files[key] = ResolveRelative(p.String(key), file);
    p.Finish();
  }
  if (root.Has("platform"))
    cfg.platform_file = ResolveRelative(root.String("platform"), file);
  else
    root.Raw("platform");
  root.Finish();
  return cfg;
}

washout::Condition ResolveCondition(const TaskConfig& cfg, const std::string& name) {
  for (const auto& c : cfg.conditions)
    if (c.name == name) return c;
  washout::Condition c;
  if (washout::ParseConditionName(name, &c)) return c;
  std::string names;
  for (const auto& k : cfg.conditions) names += (names.empty() ? "" : ", ") + k.name;
  throw InputError("--condition '" + name + "': unknown condition (configured: " + names +
                   "; or give a pair as k<K>-w<omega>, e.g. k0.8-w0.3)");
}

task::MotionSetup LoadMotionSetup(const TaskConfig& cfg, const std::string& platform_file,
                                  const std::string& washout_file) {
  task::MotionSetup m;
  const std::string pf = !platform_file.empty()       ? platform_file
                         : !cfg.platform_file.empty() ? cfg.platform_file
                                                      : config::DefaultPlatformFile();
  m.platform = config::LoadPlatformConfig(pf);
  if (!washout_file.empty()) m.chain = config::LoadChainSpec(washout_file);
  return m;
}

std::string DefaultPilotFile(const TaskConfig& cfg, const washout::Condition& c) {
  if (auto it = cfg.pilot_files.find(c.name); it != cfg.pilot_files.end()) return it->second;
  const char* key = washout::IsNoMotion(c) ? "no-motion" : "motion";
  if (auto it = cfg.pilot_files.find(key); it != cfg.pilot_files.end()) return it->second;
  throw InputError(cfg.file + ": key 'pilots': no pilot for condition '" + c.name + "' (add '" + key + "')");
}

}  // namespace cybercue::config
