// cybercue demo: the seed's motion conditions flown by the simulated pilot,
// with a table of performance, crossover and the Schroeder point.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>

#include "command.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/loop_analysis.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::app {
namespace {

struct DemoOptions {
  std::string config;
  std::string out_dir = "out/demo";
  uint64_t seed = 1;
  std::string platform;
};

double WindowRmsDeg(const std::vector<task::RunRow>& rows, size_t first, double task::RunRow::*m) {
  double acc = 0;
  for (size_t k = first; k < rows.size(); ++k) acc += rows[k].*m * rows[k].*m;
  return std::sqrt(acc / static_cast<double>(rows.size() - first)) * 180.0 / std::numbers::pi;
}

int RunDemo(const DemoOptions& o) {
  const auto cfg = config::LoadTaskConfig(o.config.empty() ? config::DefaultTaskFile() : o.config);
  const auto crit = config::LoadSchroederCriterion(cfg.criterion_file);
  std::filesystem::create_directories(o.out_dir);
  const auto motion = config::LoadMotionSetup(cfg, o.platform, "");
  const long long n = cfg.task.ticks();
  const size_t first = static_cast<size_t>(n - cfg.task.window_ticks());

  std::printf(
      "cybercue demo: %zu conditions, simulated pilot (seed %llu), %.0f s runs, "
      "statistics over the last %.2f s\n\n",
      cfg.conditions.size(), static_cast<unsigned long long>(o.seed), cfg.task.duration, cfg.task.window);
  std::printf("%-12s %9s %9s %11s %11s %9s %9s  %-7s %s\n", "condition", "rms_e_deg", "rms_u_deg", "wc_d_rad_s",
              "wc_t_rad_s", "gain_1", "phase_1", "region", "pilot");
  for (const auto& c : cfg.conditions) {
    const std::string pilot_file = config::DefaultPilotFile(cfg, c);
    const auto params = config::LoadPilotFile(pilot_file);
    pilot::SimulatedPilot pilot(params, cfg.task.dt, o.seed, true);
    task::RollTrackingTask task(cfg.task, c, motion);
    const auto rows = task::RunOffline(task, pilot, n);
    io::WriteRunCsv(o.out_dir + "/" + c.name + ".csv", rows);
    const auto loop = pilot::AnalyzeLoop(params, signal::Scale(cfg.task.aircraft_tf, cfg.task.stick_gain), c);
    const auto pt = fidelity::Evaluate(crit, c);
    std::printf("%-12s %9.4f %9.4f %11.3f %11.3f %9.3f %9.2f  %-7s %s%s\n", c.name.c_str(),
                WindowRmsDeg(rows, first, &task::RunRow::e), WindowRmsDeg(rows, first, &task::RunRow::u),
                loop.disturbance.crossover, loop.target.crossover, pt.gain, pt.phase_deg, pt.region.c_str(),
                std::filesystem::path(pilot_file).filename().c_str(), loop.stable ? "" : "  UNSTABLE");
  }
  std::printf(
      "\nwc_d / wc_t: crossover of the disturbance / target open loop; gain_1, phase_1:\n"
      "washout gain and phase (deg) at 1 rad/s (Schroeder, Fig. 6). Runs: %s/<condition>.csv\n",
      o.out_dir.c_str());
  return 0;
}

Registrar demo_command{
    "demo", "Fly every configured condition with the simulated pilot and print a summary table",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<DemoOptions>();
      sub.add_option("--config", o->config, "Task file (default: shipped config/roll-tracking.yaml)");
      sub.add_option("--out-dir", o->out_dir, "Where the run CSVs go")->capture_default_str();
      sub.add_option("--seed", o->seed, "Remnant seed")->capture_default_str();
      sub.add_option("--platform", o->platform, "Platform file (default: the config's, config/platform/simona.yaml)");
      return [o] { return RunDemo(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
