#pragma once
// Washout tuning for a platform and a task (`cybercue tune`;
// docs/cueing-design.md section 5): which parameters of a washout chain give
// the highest-fidelity cues while, for every record of a motion set, the
// platform's limiter never engages and every leg keeps a stroke margin.
//
// Problem. Parameters x (paths into the chain, each with bounds) ->
//   fidelity cost F(x) >= 0 (0 = perfect), from the chain's linearised
//   response (linear_response.h):
//     schroeder: per listed aircraft channel c, the main simulator output at
//       `frequency` (1 rad/s): gain G_c and phase phi_c (deg);
//       d_c^2 = ((1 - G_c)/gain_scale)^2 + (phi_c/phase_scale_deg)^2,
//       F = sum_c d_c^2. The default scales (0.4, 30 deg) are the extent of
//       Schroeder's high-fidelity region (gain 0.6..1, phase 0..30 deg), so
//       d_c <= 1 is about "inside high".
//     omct: per target point (input, output, omega, gain, phase):
//       F = mean of (20 log10(G/G_t)/gain_scale_db)^2 + (wrap(phi - phi_t)/phase_scale_deg)^2.
//     perceived: per listed aircraft channel c and frequency w, the perceived
//       error of a unit sine of c on every simulator output o (perception.h,
//       PerceivedError: e_co = |H_o(jw) G_co(jw) - H_c(jw) delta_co|, the
//       perception model's canals on rates, otoliths on specific force), in
//       thresholds of o: d_cw^2 = sum_o (e_co / threshold_o)^2,
//       F = mean over (c, w) of d_cw^2. With H = 1 it is the raw error
//       sum_o |G_co - delta_co|^2 / threshold_o^2; the canals' and otoliths'
//       low-frequency attenuation discounts slow errors (washout), the
//       cross-coupled outputs count (tilt coordination's false rotation).
//   stroke S(x) = max over records and ticks of LengthUsage(IK(washout request))
//     (0 at neutral, 1 at a leg end; the request before the limiter, so it
//     keeps growing past the limits), speed V(x) = max |l_k - l_{k-1}| /
//     (leg_speed_max dt) of the request's legs.
//   Constraints: S <= s_max = min(1 - stroke_margin, knee), V <= knee, and the
//   limiter idle (it engages exactly when S or V exceeds its knee, limiter.h).
// Search, per stroke budget b (the Pareto sweep; the last budget is s_max):
//   minimise F subject to g(x) = max(S/b, V/knee) - 1 <= 0, in unit-scaled
//   coordinates: NLopt GN_DIRECT_L (deterministic global search on the
//   penalised cost F + 10 + 100 g for g > 0) for `global_evals` evaluations,
//   then LN_COBYLA (g as a nonlinear inequality constraint) from the best
//   point for `local_evals`. The result of a budget is the best feasible
//   point evaluated (never an infeasible one). Budgets run in parallel on a
//   thread pool (threads beyond the number of budgets measure one
//   candidate's records in parallel); each optimisation is a deterministic
//   sequence of evaluations, so results do not depend on the thread count.
// Offline: allocates freely; nothing here runs in the tick.
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

#include "cybercue/io/schema.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/cueing/linear_response.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/aircraft_motion.h"
#include "cybercue/washout/chain.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::cueing {

// A tuned parameter: `path` is
//   <channel name>.blocks[<i>].<field>   field of that block: k (gain, high_pass,
//                                        low_pass), omega, zeta, omega_b, rate, limit
//   scale.<in> | limit.<in>              in = fx fy fz p q r
// with bounds lo <= x <= hi (lo < hi; lo > 0 for fields that must be positive).
struct TuneParameter {
  std::string path;
  double lo = 0.0, hi = 1.0;
  bool log = false;  // search in log(x) (lo > 0): for break frequencies over decades
};

// The closed loop of the roll task flown by the simulated pilot: `runs` runs of
// `condition` on the tune's platform with the condition's Eq. (1) washout;
// run r (0-based) uses remnant seed seed + r, i.e. exactly what
// `cybercue simulate --config E --condition C --platform P --pilot F --seed seed+r` flies.
struct ClosedLoopSource {
  std::string experiment_file;  // resolved; default the shipped roll-tracking.yaml
  std::string condition;
  std::string pilot_file;  // resolved; default the config's pilot for the condition
  int runs = 1;
  uint64_t seed = 1;
};

enum class ObjectiveType { kSchroeder, kOmct, kPerceived };

struct OmctTargetPoint {
  Channel input = Channel::kP;
  int output = 3;  // SimOutputName index
  double omega = 1.0, gain = 1.0, phase_deg = 0.0;
};

struct TuneObjective {
  ObjectiveType type = ObjectiveType::kSchroeder;
  bool actuator = false;  // include the platform's motion_model A(j omega)
  // schroeder, perceived
  std::vector<Channel> channels{Channel::kP};
  double frequency = 1.0;         // rad/s
  double gain_scale = 0.4;        // -
  double phase_scale_deg = 30.0;  // deg
  std::string criterion_file;     // regions for the rotational channels (report only)
  // omct
  std::string target_file;
  std::vector<OmctTargetPoint> target;
  double gain_scale_db = 3.0;
  // perceived
  std::vector<double> frequencies{1.0};  // rad/s
  std::string perception_file;           // resolved; default DefaultPerceptionFile()
  PerceptionModel perception;
};

struct TuneSearch {
  int global_evals = 150;
  int local_evals = 60;
  int pareto_points = 6;           // budgets, the last is s_max
  double pareto_min_stroke = 0.2;  // the smallest budget
};

struct TuneSpec {
  std::string file;
  std::string platform_file;
  platform::PlatformConfig platform;
  std::string chain_file;
  washout::ChainSpec chain;
  std::vector<TuneParameter> parameters;
  std::vector<ClosedLoopSource> closed_loop;
  std::vector<std::string> run_files;       // resolved
  std::vector<std::string> aircraft_files;  // resolved
  TuneObjective objective;
  double stroke_margin = 0.05;
  TuneSearch search;
  int check_repetitions = 2;  // runs per subject of the written experiment plan
  double dt = 0.01;
};

// Spec file (config/tune/*.yaml; relative paths are relative to it; unknown
// keys are errors). Its keys, types, defaults and ranges are declared once, in
// TuneSpecSchema() (docs/cueing-design.md's table is generated from it), e.g.
//   chain: ../washout/classical.yaml
//   parameters: [{path: 'roll-eq1.blocks[0].k', min: 0.1, max: 1.0}]
//   motion: {closed_loop: [{condition: one-to-one, runs: 3}]}
// Errors: InputError "<file>:<line>: key '<path>': <problem>" (lo > hi, a
// parameter not in the chain, an empty motion set, ...).
TuneSpec LoadTuneSpec(const std::string& file);
// Every key of a tune spec: what LoadTuneSpec reads and docs/cueing-design.md lists.
const io::Schema<TuneSpec>& TuneSpecSchema();

// OMCT target file:
//   gain_scale_db: 3
//   phase_scale_deg: 30
//   points:
//     - {input: p, output: p_sim, omega: 1.0, gain: 0.8, phase_deg: 15}
// Fills objective.target, gain_scale_db, phase_scale_deg.
void LoadOmctTarget(const std::string& file, TuneObjective* objective);

// A motion record: aircraft motion at the tune's dt.
struct MotionRecord {
  std::string name;
  std::vector<washout::AircraftMotion> motion;
};

// Aircraft motion CSV, the format `cue --motion` reads (ReadMotionCsv, cue.h:
// '#' header comments, errors by line): columns t (s; from 0, uniform at
// dt), fx, fy, fz (m/s^2, body axes; specific force minus level 1 g unless
// the header comment declares `specific_force: total`, when 1 g is added to
// fz), p, q, r (rad/s), and optionally phi, theta, psi (rad; otherwise
// integrated from the body rates through the Euler kinematics, trapezoid,
// from 0). p_dot, q_dot, r_dot by central differences (one-sided at the
// ends). Other columns are ignored.
MotionRecord ReadAircraftMotionCsv(const std::string& file, double dt);
// A run CSV: the aircraft's roll phi (deg in the file); p and p_dot by
// central differences (the roll task's aircraft rolls only, so p = phi_dot).
MotionRecord ReadRunMotion(const std::string& file, double dt);
// Every record of the spec: closed-loop runs (simulated here, in parallel on
// `threads` workers, 0 = all cores), then run files, then aircraft files.
std::vector<MotionRecord> BuildMotionSet(const TuneSpec& spec, int threads = 0);

// The chain with the parameters set to x (natural units). Throws InputError
// (naming the chain and path) for a path that is not in the chain.
washout::ChainSpec ApplyParameters(const washout::ChainSpec& base, const std::vector<TuneParameter>& params,
                                   const std::vector<double>& x);
// Reads the current value of a parameter in a chain.
double ParameterValue(const washout::ChainSpec& chain, const std::string& path);

// One record through washout -> limiter -> IK (platform::MotionSystem).
struct RecordUse {
  std::string name;
  int64_t ticks = 0;
  double stroke = 0.0;                // max LengthUsage of the request's legs
  double speed = 0.0;                 // max leg speed of the request / leg_speed_max
  int64_t limited_ticks = 0;          // ticks the limiter changed the request
  int64_t washout_limited_ticks = 0;  // ticks a washout limit acted (information)
};
RecordUse MeasureRecord(const washout::ChainSpec& chain, const platform::PlatformConfig& platform,
                        const MotionRecord& record, double dt);

struct ChannelPoint {
  std::string label;                   // "p", "p->p_sim@1" (omct) or "p@1" (perceived)
  double gain = 0.0, phase_deg = 0.0;  // of the channel's own output
  double distance = 0.0;               // d_c (or the OMCT point's term, square-rooted; perceived: d_cw)
  std::string region;                  // Schroeder region (rotational channels), else ""
};

// F(chain) and its per-channel points (see the header comment).
double FidelityCost(const TuneObjective& objective, const washout::ChainSpec& chain,
                    const platform::PlatformConfig& platform, std::vector<ChannelPoint>* points = nullptr);

struct Evaluation {
  std::vector<double> x;  // natural units
  double cost = 0.0;      // F
  std::vector<ChannelPoint> points;
  double stroke = 0.0, speed = 0.0;
  int64_t limited_ticks = 0, washout_limited_ticks = 0;
  std::vector<RecordUse> records;
  bool feasible = false;  // S <= budget, V <= knee, limiter idle
  double budget = 0.0;    // the stroke budget it was found for
};

// Evaluates x against a stroke budget (and the knee for speed); the records
// are measured on `threads` workers (the result does not depend on it).
Evaluation EvaluateCandidate(const TuneSpec& spec, const std::vector<MotionRecord>& records,
                             const std::vector<double>& x, double budget, int threads = 1);

struct TuneResult {
  Evaluation best;                // lowest F that meets s_max, rounded (see RoundParameters)
  Evaluation start;               // the chain as given
  std::vector<Evaluation> sweep;  // one per budget, in budget order (best feasible found)
  std::vector<size_t> front;      // indices into sweep: feasible, mutually non-dominated, by stroke
  double stroke_limit = 0.0;      // s_max
  double knee = 0.0;
  int64_t evaluations = 0;
  double seconds = 0.0;
  int threads = 1;
};

// The whole search. `threads` 0 = all cores.
TuneResult RunTune(const TuneSpec& spec, const std::vector<MotionRecord>& records, int threads = 0);

// x rounded to `digits` significant digits, clamped to the bounds.
std::vector<double> RoundParameters(const std::vector<TuneParameter>& params, const std::vector<double>& x, int digits);

// True when a dominates b in (stroke, cost): no worse in both, better in one.
bool Dominates(const Evaluation& a, const Evaluation& b);

// A chain file LoadChainSpec reads back to the same spec (every value in
// shortest round-trip form). `comment` lines are prefixed with "# ".
std::string ChainToYaml(const washout::ChainSpec& chain, const std::string& comment);

// The chain is the seed's Eq. (1) (one channel phi -> roll, one first-order
// high-pass or a gain): its condition, named k<K>-w<omega>.
bool AsEq1Condition(const washout::ChainSpec& chain, washout::Condition* out);

}  // namespace cybercue::cueing
