#pragma once
// The options every command that flies the task shares (simulate, replay,
// host), declared and resolved in one place so their names, help and
// defaults cannot drift apart.
#include <string>

#include <CLI/CLI.hpp>

#include <memory>

#include "cybercue/config/task_config.h"
#include "cybercue/cueing/run_columns.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::app {

struct RunInputs {
  std::string config;     // --config, default: the shipped config/roll-tracking.yaml
  std::string condition;  // --condition NAME or k<K>-w<omega>
  std::string platform;   // --platform, default: the config's `platform`
  std::string washout;    // --washout, default: the condition's Eq. (1) chain

  void AddOptions(CLI::App& sub) {
    sub.add_option("--config", config, "Task file (default: shipped config/roll-tracking.yaml)");
    sub.add_option("--condition", condition, "Motion condition name, or k<K>-w<omega>")->required();
    sub.add_option("--platform", platform,
                   "Platform file (default: the config's `platform`, config/platform/simona.yaml)");
    sub.add_option("--washout", washout,
                   "Washout chain file replacing the condition's Eq. (1) chain (see config/washout/)");
  }
};

// What a run flies is host::RunSetup, resolved from these options by
// host::ResolveRun(in.config, in.condition, in.platform, in.washout)
// (host/run_setup.h: the library's one resolver, shared with `session`).

// The simulated pilot's options (simulate, host --stick pilot), and the one
// place that builds the pilot from them, so host and simulate fly the same
// pilot bit for bit.
struct PilotInputs {
  std::string file;            // --pilot: YAML pilot or identify result JSON
  uint64_t seed = 1;           // --seed: remnant noise seed
  std::string remnant = "on";  // --remnant on|off

  void AddOptions(CLI::App& sub, const std::string& when = "") {
    sub.add_option("--pilot", file,
                   when +
                       "Pilot file: YAML (K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm, "
                       "remnant: {K_n, T_n}) or an identifier result JSON (remnant off). "
                       "Default: the config's pilots entry for the condition");
    sub.add_option("--seed", seed, when + "Remnant noise seed (unsigned 64-bit)")->capture_default_str();
    sub.add_option("--remnant", remnant, when + "Remnant noise: on or off")
        ->check(CLI::IsMember({"on", "off"}))
        ->capture_default_str();
  }

  std::unique_ptr<pilot::SimulatedPilot> Make(const host::RunSetup& r) const {
    return host::MakePilot(r, file, seed, remnant == "on");
  }
};

// --sim-cue (simulate, replay): append what the simulator pilot felt,
// f_x_sim f_y_sim f_z_sim (m/s^2) p_sim q_sim r_sim (deg/s), at the washout
// chain's cabin reference point (pilot_reference_point.cabin; the platform
// origin for the Eq. (1) chains), from the pose setpoints (cueing/run_columns.h).
inline void AddSimCueFlag(CLI::App& sub, bool* on) {
  sub.add_flag("--sim-cue", *on,
               "Append f_x_sim,f_y_sim,f_z_sim (m/s^2),p_sim,q_sim,r_sim (deg/s): the specific force and "
               "rates the simulator pilot felt at the chain's cabin reference point");
}

inline void WriteRun(const std::string& out, const std::vector<task::RunRow>& rows, const host::RunSetup& r,
                     bool sim_cue) {
  if (!sim_cue) return io::WriteRunCsv(out, rows);
  const Eigen::Vector3d cabin = r.motion.chain ? r.motion.chain->cabin_point : Eigen::Vector3d::Zero();
  const io::ExtraColumns extra = cueing::SimulatorCueColumns(rows, cabin, r.cfg.task.dt);
  io::WriteRunCsv(out, rows, &extra);
}

}  // namespace cybercue::app
