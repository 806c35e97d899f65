#pragma once
// Cue any aircraft motion: a recorded time series of specific force and body
// rates through the complete chain
//   washout chain -> smooth limiter -> IK -> [actuator model -> FK] ->
//   the simulator pilot's specific force and rates (simulator_cue.h) ->
//   perceived motion of aircraft and simulator (perception.h),
// with the metrics of the fit (`cybercue cue`, docs/cueing.md). The chain
// is platform::MotionSystem, the object the task and the host tick.
//
// Cue a file in a few lines:
//   #include "cybercue/config/chain_file.h"
//   #include "cybercue/config/platform_file.h"
//   #include "cybercue/cueing/cue.h"
//   using namespace cybercue;
//   const auto motion = cueing::ReadMotionCsv("flight.csv");
//   cueing::CueOptions opt;
//   opt.specific_force = cueing::SpecificForce::kTotal;   // fz ~ -9.81 in level flight
//   const auto result = cueing::Cue(motion, config::LoadChainSpec("config/washout/classical.yaml"),
//                                   config::LoadPlatformConfig(config::DefaultPlatformFile()), opt);
//   cueing::WriteCueFiles(result, "out");        // out/cue.csv, out/cue.json
//   const auto& pitch = result.table.Column("pitch");   // deg, one value per tick
//
// Motion file (CSV; a header of column names; '#' lines are comments):
//   t            s, strictly increasing, uniform (each t within 1 % of dt of
//                the grid t0 + k dt, dt = (t_last - t0)/(n - 1)); any rate
//   fx fy fz     m/s^2, specific force, body axes (x fwd, y right, z down),
//                at the point the chain's pilot_reference_point.aircraft
//                names (its offset from the point the file gives)
//   p q r        rad/s, body rates
//   phi theta psi  optional, rad (otherwise integrated from the rates through
//                the Euler kinematics, trapezoid, from 0)
//   a header comment "# specific_force: total|incremental" declares the
//   convention: total is what an accelerometer reads (fz ~ -g level),
//   incremental has the level 1 g removed (fz ~ 0 level; the chain's own).
// Other columns are ignored.
//
// Offline: allocates freely; nothing here runs in the tick.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/cueing/perception.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"
#include "cybercue/washout/lti_filter.h"

namespace cybercue::cueing {

enum class SpecificForce { kUndeclared, kTotal, kIncremental };
const char* SpecificForceName(SpecificForce s);  // "undeclared", "total", "incremental"
// false unless `s` is "total" or "incremental".
bool ParseSpecificForce(const std::string& s, SpecificForce* out);

// A motion time series as given (file or arrays), not yet checked.
struct MotionSeries {
  std::string source = "motion";                        // file name, for messages
  std::vector<double> t, fx, fy, fz, p, q, r;           // s, m/s^2, rad/s
  std::vector<double> phi, theta, psi;                  // rad; empty when not given
  SpecificForce declared = SpecificForce::kUndeclared;  // the header comment
  int declared_line = 0;                                // its line (0: none)
  std::vector<int> line_of_row;                         // file line of each row (empty: arrays)
};

// Reads a motion CSV (format in the header comment). Throws InputError
// "<file>:<line>: <problem>" for a missing file or column, a non-numeric,
// NaN or Inf cell (naming its column), a ragged row or an unknown
// specific_force comment. The time axis is checked by Cue().
MotionSeries ReadMotionCsv(const std::string& file);

// Refuses motion read as incremental whose fz averages within 30 % of 1 g
// (either sign) over its first second: it includes gravity. InputError
// "<file>: fz looks like it includes gravity (mean M m/s^2 over the first
// 1 s): <remedy>".
void CheckIncrementalFz(const MotionSeries& mo, const std::string& remedy);

struct CueOptions {
  // The convention of fx, fy, fz. kUndeclared: the file's header comment must
  // state it (and must agree when both do).
  SpecificForce specific_force = SpecificForce::kUndeclared;
  // How the inputs vary between samples: the resampling to `rate_hz` and the
  // discretisation of every linear washout block (lti_filter.h).
  washout::Hold hold = washout::Hold::kLinear;
  double rate_hz = 0.0;                       // Hz, the chain's rate; 0 = the file's own rate
  bool actuator = true;                       // the platform's motion_model (even if the file leaves it off)
  std::optional<PerceptionModel> perception;  // default: DefaultPerceptionFile()
  std::string washout_label, platform_label;  // for cue.json (default: the sources)
};

// The columns of cue.csv, in order (CueColumnNames()), one row per tick.
struct CueTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // Throws InputError for an unknown name.
  const std::vector<double>& Column(const std::string& name) const;
};
// t; fx fy fz (m/s^2, the file's convention) p q r (rad/s) as used; x y z (m)
// roll pitch yaw (deg) the pose setpoint; l1..l6 (m) leg setpoints; limited
// (0/1); f_x_sim f_y_sim f_z_sim (m/s^2, minus level 1 g) p_sim q_sim r_sim
// (deg/s); perceived: fx_perc fy_perc fz_perc (m/s^2, minus level 1 g, at the
// pilot reference point) p_perc q_perc r_perc (rad/s), f_x_sim_perc ..
// f_z_sim_perc (m/s^2), p_sim_perc .. r_sim_perc (deg/s).
const std::vector<std::string>& CueColumnNames();

// Aircraft against simulator for one axis (fx fy fz m/s^2, p q r rad/s). The
// aircraft side is the motion at the pilot reference point, minus level 1 g
// (f + w_dot x r + w x (w x r)); the simulator side the pilot's cue.
struct AxisMetrics {
  double rms_difference = 0.0;  // sqrt(mean((sim - aircraft)^2)), SI
  double correlation = 0.0;     // Pearson; NaN when either side is constant
  double perceived_rms_difference = 0.0;
  double perceived_correlation = 0.0;
  double threshold = 0.0;                  // SI, the perception model's
  double perceived_above_threshold = 0.0;  // fraction of ticks |perceived difference| > threshold
};

struct CueResult {
  CueTable table;
  std::array<AxisMetrics, 6> axes{};  // fx fy fz p q r
  std::array<double, 6>
      stroke_used{};  // per leg, max over ticks of the used fraction of its stroke (LengthUsage per leg)
  std::array<double, 6> peak_leg_speed{};  // per leg, max |l_k - l_{k-1}|/dt of the setpoints, m/s
  int64_t ticks = 0, limited_ticks = 0, washout_limited_ticks = 0, fk_faults = 0;
  // settings used
  std::string motion_source, washout_label, platform_label, perception_file, perception_name;
  SpecificForce specific_force = SpecificForce::kIncremental;
  washout::Hold hold = washout::Hold::kLinear;
  double file_rate_hz = 0.0, rate_hz = 0.0, dt = 0.0;
  bool actuator = true, attitude_from_file = false;
  platform::MotionModelParams actuator_model;  // the parameters used when `actuator`
  std::array<double, 3> aircraft_point{}, cabin_point{};
  double leg_speed_max = 0.0;            // m/s, the platform's
  double leg_min = 0.0, leg_max = 0.0;   // m
  std::array<double, 6> neutral_legs{};  // m
};

// The whole chain over the series. Throws InputError (naming the source, and
// the file line where there is one) for: fewer than 3 samples, t not
// increasing or not uniform, unequal column lengths, NaN or Inf, an
// undeclared or conflicting convention, fz that includes gravity under
// `incremental` ("fz looks like it includes gravity (mean -9.80 m/s^2 over the
// first 1 s): pass --specific-force total"), a bad rate.
CueResult Cue(const MotionSeries& motion, const washout::ChainSpec& chain, const platform::PlatformConfig& platform,
              const CueOptions& options = {});

// The aircraft and simulator sides of a cue (SI, minus level 1 g; see
// AxisMetrics), raw and perceived, per axis fx fy fz p q r.
struct CueSides {
  std::array<std::vector<double>, 6> aircraft, simulator, aircraft_perceived, simulator_perceived;
};
// The cue.csv table (CueColumnNames()) of a motion already run through the
// chain: `t`; `u` the inputs as used (fx fy fz m/s^2 in their convention, p q
// r rad/s), `g_off` the value that makes fz incremental (kGravity for total,
// 0); the setpoint `poses` (m, rad), `legs` (m) and `limited` (0/1);
// `cue_poses` the poses the pilot feels (the modelled platform, or the
// setpoints). The reference-point transfer, the simulator pilot's cue and the
// perception are computed here, so Cue() and the host (--motion CSV) give the
// same columns. Optionally the sides, for the metrics.
CueTable CueTableOf(const std::vector<double>& t, const std::array<std::vector<double>, 6>& u, double g_off,
                    const std::vector<washout::Pose>& poses, const std::vector<washout::Pose>& cue_poses,
                    const std::array<std::vector<double>, 6>& legs, const std::vector<double>& limited,
                    const Eigen::Vector3d& aircraft_point, const Eigen::Vector3d& cabin_point, double dt,
                    const PerceptionModel& perc, washout::Hold hold, CueSides* sides = nullptr);

// cue.csv: the header line and one row per tick, shortest round-trip decimals
// (limited as 0/1).
std::string CueCsvText(const CueResult& r);
// cue.json: settings, per-axis metrics, legs, limited ticks.
std::string CueJsonText(const CueResult& r);
// Writes DIR/cue.csv and DIR/cue.json (creating DIR), each whole or not at all.
void WriteCueFiles(const CueResult& r, const std::string& dir);

}  // namespace cybercue::cueing
