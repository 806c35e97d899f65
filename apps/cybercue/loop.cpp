// cybercue loop: crossover frequencies, phase and gain margins of the target
// and disturbance open loops and closed-loop stability (Nyquist, exact
// delays) for a pilot and a condition. See pilot/loop_analysis.h.
#include <cmath>
#include <cstdio>
#include <string>

#include "command.h"
#include "cybercue/io/json.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/io/number.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::app {
namespace {

struct LoopCmdOptions {
  std::string config;
  std::string condition;
  std::string pilot;
  bool json = false;
  bool hold = false;
};

std::string Txt(double v, const char* fmt) {
  if (std::isnan(v)) return "none";
  if (std::isinf(v)) return "inf";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

using io::JsonString;

// Margins in JSON: 6 significant digits, null where a margin does not exist.
constexpr io::NumberFormat kMarginJson = io::General(6, "null");

std::string JsonMargins(const pilot::LoopMargins& m) {
  std::string crossings = "[";
  for (size_t i = 0; i < m.crossings.size(); ++i)
    crossings += (i ? ", " : "") + io::FormatNumber(m.crossings[i], kMarginJson);
  crossings += "]";
  return "{\"crossover_rad_s\": " + io::FormatNumber(m.crossover, kMarginJson) +
         ", \"phase_margin_deg\": " + io::FormatNumber(m.phase_margin_deg, kMarginJson) +
         ", \"phase_crossover_rad_s\": " + io::FormatNumber(m.phase_crossover, kMarginJson) +
         ", \"gain_margin_db\": " + io::FormatNumber(m.gain_margin_db, kMarginJson) +
         ", \"crossings_rad_s\": " + crossings + "}";
}

int RunLoop(const LoopCmdOptions& o) {
  const auto cfg = config::LoadTaskConfig(o.config.empty() ? config::DefaultTaskFile() : o.config);
  const auto cond = config::ResolveCondition(cfg, o.condition);
  const std::string pilot_file = o.pilot.empty() ? config::DefaultPilotFile(cfg, cond) : o.pilot;
  pilot::LoopOptions opt;
  if (o.hold) opt.hold_dt = cfg.task.dt;
  const auto hc = signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain);
  pilot::LoopFigures f;
  // An identify result of a pilot-model structure (its JSON has `structure`)
  // is analysed with that structure's channels; anything else is a pilot file.
  if (io::YamlMap::LoadFile(pilot_file).Has("structure")) {
    const ident::ResultFile rf = ident::LoadResultFile(pilot_file);
    f = pilot::AnalyzeLoop(*rf.structure, rf.values, hc, cond, opt);
  } else {
    f = pilot::AnalyzeLoop(config::LoadPilotFile(pilot_file), hc, cond, opt);
  }
  const char* method = "nyquist-disturbance-loop-exact-delays";
  if (o.json) {
    std::printf(
        "{\"condition\": %s, \"K\": %s, \"omega\": %s, \"pilot\": %s, \"stick_hold\": %s,\n"
        " \"disturbance\": %s,\n \"target\": %s,\n"
        " \"stable\": %s, \"rhp_closed_loop_poles\": %d, \"stability_method\": \"%s\"}\n",
        JsonString(cond.name).c_str(), io::FormatNumber(cond.K, kMarginJson).c_str(),
        io::FormatNumber(cond.omega, kMarginJson).c_str(), JsonString(pilot_file).c_str(), o.hold ? "true" : "false",
        JsonMargins(f.disturbance).c_str(), JsonMargins(f.target).c_str(), f.stable ? "true" : "false",
        f.rhp_closed_loop_poles, method);
    return 0;
  }
  std::printf("condition   %s (K %g, omega %g rad/s)\n", cond.name.c_str(), cond.K, cond.omega);
  std::printf("pilot       %s\n", pilot_file.c_str());
  std::printf("model       %s\n", o.hold ? "continuous + stick zero-order hold" : "continuous, delays exact");
  std::printf("%-12s %16s %17s %20s %15s\n", "loop", "crossover_rad_s", "phase_margin_deg", "phase_crossover_rad_s",
              "gain_margin_db");
  for (const auto& [name, m] : {std::pair{"disturbance", &f.disturbance}, std::pair{"target", &f.target}})
    std::printf("%-12s %16s %17s %20s %15s\n", name, Txt(m->crossover, "%.3f").c_str(),
                Txt(m->phase_margin_deg, "%.1f").c_str(), Txt(m->phase_crossover, "%.3f").c_str(),
                Txt(m->gain_margin_db, "%.1f").c_str());
  std::printf("closed loop %s (Nyquist on the disturbance loop: %d right-half-plane poles)\n",
              f.stable ? "stable" : "UNSTABLE", f.rhp_closed_loop_poles);
  return 0;
}

Registrar loop_command{
    "loop", "Crossover frequencies, margins and stability of the pilot-aircraft loops", [](CLI::App& sub) -> Action {
      auto o = std::make_shared<LoopCmdOptions>();
      sub.add_option("--config", o->config, "Task file (default: shipped config/roll-tracking.yaml)");
      sub.add_option("--condition", o->condition, "Motion condition name, or k<K>-w<omega>")->required();
      sub.add_option(
          "--pilot", o->pilot,
          "Pilot file, or an identify result JSON (of the seed's model or of a pilot-model file: its channels) "
          "(default: the config's pilots entry for the condition)");
      sub.add_flag("--json", o->json, "Print JSON");
      sub.add_flag("--hold", o->hold, "Include the stick's zero-order hold (one tick) in the aircraft");
      return [o] { return RunLoop(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
