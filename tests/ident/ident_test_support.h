#pragma once
// Closed-loop data for the identifier's tests: the roll-tracking task of the
// shipped config flown by pilot::SimulatedPilot, optionally with the whole
// loop at a higher rate and decimated to 100 Hz.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::ident::test {

inline config::TaskConfig Config() {
  return config::LoadTaskConfig(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
}

// One run at sample period dt_sim, decimated to every `decimate`-th sample.
inline RunSignals SimulateRun(const config::TaskConfig& cfg, const std::string& condition, const pilot::PilotParams& p,
                              double dt_sim, int decimate, uint64_t seed, bool remnant) {
  task::TaskParams tp = cfg.task;
  tp.dt = dt_sim;
  task::RollTrackingTask task(tp, config::ResolveCondition(cfg, condition), config::DefaultMotionSetup());
  pilot::SimulatedPilot pilot(p, dt_sim, seed, remnant);
  const auto rows = task::RunOffline(task, pilot, tp.ticks());
  RunSignals r;
  r.name = condition + "-seed" + std::to_string(seed);
  for (size_t k = 0; k < rows.size(); k += static_cast<size_t>(decimate)) {
    r.t.push_back(static_cast<double>(k / static_cast<size_t>(decimate)) * dt_sim * decimate);
    r.ft.push_back(rows[k].ft);
    r.fd.push_back(rows[k].fd);
    r.e.push_back(rows[k].e);
    r.phi_w.push_back(rows[k].phi_w);
    r.u.push_back(rows[k].u);
  }
  return r;
}

// Remnant gain K_n (rad s^0.5, pilot/simulated_pilot.h) giving about 80 %
// VAF on one run for TruePilot(condition).
inline double RemnantGain80(const std::string& condition) {
  if (condition == "no-motion") return 0.0075;
  if (condition == "k0.5-w0.5") return 0.0062;
  return 0.0052;
}
inline constexpr double kRemnantGain80 = 0.0052;  // k1-w0.5, one-to-one

// True pilots following the seed's Fig. 7 trends: K_v rises and T_L falls
// with motion fidelity; K_m, tau_v, tau_m about constant; (1, 0.5) and (1, 0)
// give the same behaviour (the seed: "highly similar").
inline pilot::PilotParams TruePilot(const std::string& condition) {
  pilot::PilotParams p;  // scale of config/pilots/*.yaml
  p.tau_v = 0.28;
  p.tau_m = 0.18;
  p.omega_nm = 10.0;
  p.zeta_nm = 0.25;
  p.remnant.T_n = 0.2;
  if (condition == "no-motion") {
    p.K_v = 1.40;
    p.T_L = 0.50;
    p.K_m = 0.0;
  } else if (condition == "k0.5-w0.5") {
    p.K_v = 1.60;
    p.T_L = 0.35;
    p.K_m = 2.0;
  } else {  // k1-w0.5 and one-to-one
    p.K_v = 1.80;
    p.T_L = 0.22;
    p.K_m = 2.0;
  }
  return p;
}

// Writes a run in the run CSV format (angles and u in degrees).
inline void WriteRun(const std::string& path, const RunSignals& r) {
  std::vector<task::RunRow> rows(r.t.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    rows[k].k = static_cast<int64_t>(k);
    rows[k].t = r.t[k];
    rows[k].ft = r.ft.empty() ? 0.0 : r.ft[k];
    rows[k].fd = r.fd.empty() ? 0.0 : r.fd[k];
    rows[k].e = r.e[k];
    rows[k].phi = rows[k].ft - r.e[k];
    rows[k].phi_w = r.phi_w[k];
    rows[k].u = r.u[k];
  }
  io::WriteRunCsv(path, rows);
}

// In kParamNames order (ident::ToArray, param_layout.h).
inline std::array<double, kNumParams> ParamArray(const pilot::PilotParams& p) { return ToArray(p); }

}  // namespace cybercue::ident::test
