#pragma once
// Offline pilot-model identifier: time-domain output-error maximum
// likelihood for the multimodal pilot model of the seed's Fig. 4
// (pilot/pilot_model.h),
//   u_hat = Hpv e - Hpm phi_w,
//   Hpv = K_v (1 + T_L s) e^(-tau_v s) Hnm,   Hpm = K_m s^2 Hsc e^(-tau_m s) Hnm,
// from measured e, phi_w and u (rad). See docs/identification.md for the
// method, bounds, uncertainty and measured speed.
//
// Method in brief:
//  * Runs of one condition are averaged sample by sample over the whole run
//    (run-in included); the model is simulated from the first sample, the
//    cost covers the measurement window [window_start, end) only.
//  * Channels are simulated with a non-causal cubic input reconstruction and
//    exact discretisation (ident/channel.h); delays are fractional.
//  * u_hat is linear in (K_v, K_v T_L, K_m) given theta = (tau_v, tau_m,
//    omega_nm, zeta_nm): variable projection solves those by least squares
//    inside an NLopt global search over theta (MLSL with low-discrepancy
//    starts and BOBYQA local searches, seeded), then a BOBYQA polish of all
//    parameters within the bounds.
//  * sigma^2 = RSS/N at the optimum; log-likelihood, AIC and BIC from it.
//  * Standard errors: Cramer-Rao bound with a coloured-residual (sandwich,
//    Bartlett-weighted residual autocovariance) correction.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/ident/param_layout.h"
#include "cybercue/ident/quality.h"
#include "cybercue/ident/washout_fit.h"
#include "cybercue/pilot/model_structure.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/task/roll_tracking_task.h"
#include "cybercue/task/run_record.h"

namespace cybercue::ident {

enum class ModelKind { kAuto, kMultimodal, kVisual };
std::string ToString(ModelKind k);
ModelKind ParseModelKind(const std::string& s);  // "multimodal" | "visual" | "auto"

// Parameter names, order, bounds and the optimisers' vectors: param_layout.h.

// How the model's initial state at the first sample is treated.
enum class InitialState {
  kAuto,      // kRest if the record starts at rest (CheckRecordStart), else kEstimate
  kRest,      // the pilot and the model start from rest at the first sample
  kEstimate,  // the slow canal mode's initial state is an extra linear
              // nuisance parameter (motion model); the fast modes (Hnm, the
              // delays, the 0.005 s canal pole) get kSettlingSeconds before the
              // cost window: when fewer precede the window, the window's first
              // samples are discarded until they have (stated in the result)
};
std::string ToString(InitialState s);                  // "auto" | "rest" | "estimate"
InitialState ParseInitialState(const std::string& s);  // InputError naming --initial-state

inline constexpr double kSettlingSeconds = 3.0;  // s, settling of the fast modes (kEstimate)
// A record is at rest at its first sample when it starts at t = 0 and the
// loop's signals are at rest there, relative to their RMS over the record:
//   |x[0]| <= kRestRatio rms(x)  and  |x[1] - x[0]| <= kRestSlopeRatio rms(x[k+1] - x[k])
// for the controlled element's output phi (the `phi` column, else ft - e,
// else u when neither is recorded) and, with motion, phi_w. A run flown from
// rest has phi(0) = phi_w(0) = 0 exactly, and their first difference is
// second order in dt (an element of relative degree 2, as the roll aircraft:
// ~0.01 of its RMS); a window cut from a longer run at a random time passes
// the level test with probability ~2 kRestRatio/sqrt(2 pi) = 1.6 % and both
// with ~0.1 %. (An element with direct feedthrough or one integrator, flown
// by a pilot whose stick is not centred at t = 0, is judged not at rest:
// the safe side, a transient discarded.)
inline constexpr double kRestRatio = 0.02;
inline constexpr double kRestSlopeRatio = 0.1;

// NLopt global stage (variable-projection space).
enum class GlobalMethod {
  kMlslLds,  // G_MLSL_LDS + LN_BOBYQA: Sobol starts (deterministic, seed-independent)
  kMlsl,     // G_MLSL + LN_BOBYQA: pseudo-random starts from the seeded RNG
  kCrs2,     // GN_CRS2_LM: controlled random search, seeded
};

struct Options {
  ModelKind model = ModelKind::kAuto;  // auto: multimodal unless phi_w == 0
  double window_start = 8.08;          // s, start of the measurement window
  uint64_t seed = 1;                   // NLopt's RNG (nlopt::srand)
  Bounds bounds;
  InitialState initial_state = InitialState::kAuto;
  bool global_search = true;                  // false: local search from `initial`
  std::optional<pilot::PilotParams> initial;  // start for the local search
  GlobalMethod global_method = GlobalMethod::kMlsl;
  int max_global_evaluations = 1000;  // budget of the global stage
  int min_window_samples = 1024;      // "too few samples" below this
  // Noise model of the likelihood: 0 = white (plain output error); p > 0 =
  // AR(p) residual, estimated from the white fit's residual (Yule-Walker),
  // then u and the model are prewhitened by A(q) and the fit repeated (local
  // search from the white optimum): ML for coloured remnant.
  int noise_ar_order = 1;
  // Runs that are too short. run_ticks > 0: the experiment
  // config's run length in samples; a shorter run is an error naming both
  // counts, unless window_start_explicit and the window still spans at least
  // min_window_seconds (the config's base period 2 pi/omega_m, the common
  // period of every forcing sine: 81.92 s for Table 1).
  long run_ticks = 0;
  bool window_start_explicit = false;
  double min_window_seconds = 0.0;  // s
  // The task's forcing table (rad/s): near a unit root of the noise model
  // the fits are compared by their describing functions at these
  // frequencies (EstimateFrf); empty: no comparison, the AR fit is kept.
  std::vector<double> target_omega, disturbance_omega;
  // Quality flags (quality.h): the total VAF (unclipped, %) below which a
  // result is flagged low_vaf; the same default as the experiment report's.
  double min_vaf = kDefaultMinVafPercent;
  // A pilot-model structure (--model with a file or a built-in name;
  // structure.h). Unset: the seed's Fig. 4 model by `model` above, the
  // default. A structure equal to the seed's (the same blocks and parameter
  // names, as config/models/fig4.yaml) is fitted by the seed's evaluator
  // with the structure's bounds, bit for bit the default; any other by the
  // general one (structure.h, IdentifyStructure). A motion channel is dropped,
  // with a note, when phi_w is zero throughout.
  std::optional<pilot::ModelStructure> structure;
  // The general evaluator even for the seed's structure (a second method
  // for the tests).
  bool general_evaluator = false;
  // Runs to average must share one washout, checked by Eq. (1) fitted to
  // each run's phi and phi_w (CheckSameWashout). false: the caller knows they
  // do and that Eq. (1) does not describe it (a nonlinear chain such as
  // `type: mpc`, whose Eq. (1) fit differs from run to run); the fits are
  // still reported (Data::washouts).
  bool check_same_washout = true;
};

// Sets the options that come from the task's forcing: target_omega,
// disturbance_omega and min_window_seconds (their common period).
void ApplyTaskForcing(Options* o, const task::TaskParams& task);

// Validated, averaged input to the identifier. Build it with PrepareData().
struct Data {
  double dt = 0.01;                 // s
  double t0 = 0.0;                  // s, time of the first sample
  std::vector<double> e, phi_w, u;  // rad, averaged over runs, whole run
  std::vector<double> phi;          // rad, averaged, when every run has it (else empty)
  std::vector<double> ft, fd;       // rad, forcing functions (first run; may be empty)
  size_t window_begin = 0;          // first sample of the window
  int runs = 1;
  std::vector<std::string> files;  // for messages
  // Eq. (1) washout fitted to each run's phi and phi_w (empty when the runs
  // carry no phi); the runs agree within SameWashout().
  std::vector<WashoutEstimate> washouts;
  bool motion_present() const;  // phi_w not identically zero
  size_t window_samples() const { return e.size() - window_begin; }
};

// One run as columns (rad): the project's one run record (task/run_record.h),
// which io::RunData extends with the file's table.
using RunSignals = task::RunRecord;

// Runs of one condition that may be averaged (the one averaging of the
// project: `identify` through PrepareData, `experiment` through
// ident::AverageRuns in runs.h): every run's columns of one length, all runs
// of one length, sample times within kSampleTimeTolRel max(1, |t|) s and
// forcing functions ft, fd within kForcingTol rad of the first run's. The
// runs of one condition are flown with the same forcing samples and written
// at round-trip precision, so anything beyond rounding is a different
// forcing (or a different clock), not noise. Throws InputError naming both
// files and the sample.
inline constexpr double kSampleTimeTolRel = 1e-9;  // relative to max(1 s, |t|)
inline constexpr double kForcingTol = 1e-9;        // rad
void CheckRunsMatch(const std::vector<RunSignals>& runs);
// Sample-by-sample mean of runs that match (CheckRunsMatch): name, t, ft, fd
// of the first run; e, phi_w, u averaged, and phi when every run has it
// (else empty). Summed in run order and scaled by 1/runs, so one run
// averages to itself bit for bit.
RunSignals AverageRunSignals(const std::vector<RunSignals>& runs);

// Checks and averages runs: equal length, sample times and forcing functions
// (ft, fd; CheckRunsMatch), the same washout (fitted from phi, phi_w;
// CheckSameWashout), finite values, uniform sampling, the run length
// (Options::run_ticks) and enough samples in the window; the average is
// AverageRunSignals'.
// Throws InputError with a one-line message naming the file.
Data PrepareData(const std::vector<RunSignals>& runs, const Options& options);

// The forcing functions' common period, s: 2 pi / omega_0 for the largest
// omega_0 of which every omega (rad/s, > 0) is an integer multiple (to 1e-6):
// the shortest window holding a whole number of periods of every forcing
// sine (81.92 s for the seed's Table 1; the lowest sine alone, n = 5, has
// 16.4 s). 0 if there is none with omega_min/omega_0 <= 10000.
double ForcingCommonPeriod(const std::vector<double>& omega);

// Variance accounted for, %, over the window (docs/identification.md, VAF):
//   total          = 1 - var(u - u_hat)/var(u)
//   visual, motion = 1 - var(u - u_hat_channel)/var(u)        ("the channel alone")
//   visual_partial = 1 - var(u - u_hat)/var(u - u_hat_motion)  (what the visual
//   motion_partial = 1 - var(u - u_hat)/var(u - u_hat_visual)   channel adds to the other)
struct Vaf {
  double total = 0, visual = 0, motion = 0;       // %
  double visual_partial = 0, motion_partial = 0;  // %
};
// The five VAFs above (unclipped) of u for channel outputs visual and motion
// (u_hat = visual + motion; equal lengths).
Vaf ComputeVafs(const std::vector<double>& u, const std::vector<double>& visual, const std::vector<double>& motion);

// The remnant as the simulated pilot models it (pilot/simulated_pilot.h),
// n = K_n/(1 + T_n s) w, w unit white noise, fitted to the residual u - u_hat
// over the window (the seed's identification, Zaal 2009a, also
// estimates the remnant). Sampled, that is exactly AR(1):
//   n[k] = a n[k-1] + e[k],  a = exp(-dt/T_n),  var(n) = K_n^2/(2 T_n),
// so a and var(e) are the conditional least-squares (Gaussian ML) fit of the
// residual, var(a) = (1 - a^2)/N and var(var(e)) = 2 var(e)^2/N
// (asymptotically independent), and K_n, T_n and their standard errors follow
// by the delta method. The residual of averaged runs is the average of the
// runs' remnants: K_n is that of the data identified; K_n_single_run =
// K_n sqrt(runs) assumes independent remnants per run.
struct RemnantEstimate {
  double K_n = 0, T_n = 0;        // rad s^0.5, s (of the data identified)
  double se_K_n = 0, se_T_n = 0;  // standard errors, same units
  double K_n_single_run = 0;      // rad s^0.5, K_n sqrt(runs)
  double variance = 0;            // rad^2, K_n^2/(2 T_n) (the model's stationary variance)
  double share_of_var_u = 0;      // %, var(residual)/var(u) over the window
  bool valid = false;             // false: residual not positively correlated (no T_n)
};
// Fits the remnant model to a residual sampled at dt (s); var_u in rad^2.
RemnantEstimate EstimateRemnant(const std::vector<double>& residual, double dt, double var_u, int runs = 1);

// The noise model as fitted and chosen (the JSON's "noise_model"). The AR(p)
// fit is refused as degenerate when its largest root reaches
// exp(-dt/kUnitRootTimeConstant) (0.980 at 100 Hz: a remnant pole slower than
// 0.5 s, a corner below 2 rad/s, under most of the forcing band; the seed's
// remnant gives 0.95): near a unit root A(q) differences the signals, the fit
// then weights the high frequencies only and can settle on a worse pilot
// model, or the truth when the remnant really is that slow. Plain output
// error (the white fit the AR refit started from) is then reported beside it,
// and the rule chooses by a criterion neither noise model controls: the
// describing functions at the forcing frequencies (ident::EstimateFrf, van
// Paassen & Mulder), which the remnant does not bias. The fit whose Hpv (and
// Hpm, with motion) is closer to them -- the smaller median of
// |H_model - H_frf|/|H_frf| over the forcing frequencies -- is chosen; the AR
// fit on a tie or when no describing function can be estimated (no ft, fd).
// The VAF is not the rule: output error maximises it by construction, and
// with a truly slow remnant (simulated T_n = 3 s: AR 78 %, output error 87 %
// VAF) output error's higher VAF comes with K_v biased by -50 %.
inline constexpr double kUnitRootTimeConstant = 0.5;  // s
struct FitSummary {                                   // a fit that was not chosen
  pilot::PilotParams params;
  std::array<double, kNumParams> std_errors{};
  Vaf vaf_unclipped;
  double residual_variance = 0, log_likelihood = 0, aic = 0, bic = 0;
  std::vector<double> noise_ar;  // empty: white
  // A pilot-model structure's fit (Options::structure, general evaluator):
  // its parameters by its names (params/std_errors then hold the seed's by role).
  std::vector<std::string> names;
  std::vector<double> values, value_std_errors;
};
struct NoiseModelChoice {
  int order = 0;                     // Options::noise_ar_order
  std::vector<double> ar;            // the AR fit's coefficients (also when not chosen)
  double largest_root = 0.0;         // largest |z| of z^p - a_1 z^(p-1) - ... - a_p
  double unit_root_threshold = 0.0;  // exp(-dt/kUnitRootTimeConstant)
  bool unit_root = false;            // largest_root >= unit_root_threshold
  // Median relative describing-function error of each fit (NaN: not computed).
  double df_error_ar = std::numeric_limits<double>::quiet_NaN();
  double df_error_output_error = std::numeric_limits<double>::quiet_NaN();
  std::string chosen;  // "ar" | "output_error"
  std::string reason;
  std::optional<FitSummary> alternative;  // the fit not chosen (near a unit root only)
};
// Largest root modulus of z^p - a_1 z^(p-1) - ... - a_p (0 for p = 0).
double LargestArRoot(const std::vector<double>& a);

// How the record's start was judged and handled (the JSON's "record_start").
struct RecordStart {
  bool at_rest = true;
  std::string signal;                                // tested signal(s): "phi", "ft - e" or "u", "+ phi_w" with motion
  double ratio = 0.0;                                // largest |x[0]|/rms(x) of the tested signals
  double slope_ratio = 0.0;                          // largest |x[1] - x[0]|/rms(first differences)
  InitialState initial_state = InitialState::kRest;  // as resolved (kRest or kEstimate)
  std::string handling;                              // "rest" | "settled_before_window" | "transient_discarded"
  double discarded_seconds = 0.0;                    // s of the requested window not used (transient_discarded)
  std::string reason;                                // one sentence: what was found and what was done
};
// The at-rest test above on the averaged data (at_rest, signal, ratio; a
// first sample at t != 0 is never at rest).
RecordStart CheckRecordStart(const Data& d);

struct Result {
  ModelKind model = ModelKind::kMultimodal;
  pilot::PilotParams params;                          // K_m = tau_m = 0 for visual
  std::array<double, kNumParams> std_errors{};        // NaN: not estimated
  std::array<double, kNumParams> std_errors_white{};  // white-residual CRB
  Vaf vaf;                                            // clipped at 0
  Vaf vaf_unclipped;                                  // the same before clipping at 0
  double residual_variance = 0;                       // rad^2, RSS / N over the window
  double log_likelihood = 0;
  double aic = 0, bic = 0;
  int num_estimated = 0;  // parameters counted in AIC/BIC (incl. sigma^2)
  std::vector<std::string> at_bound;
  long evaluations = 0;  // model simulations, all stages
  double seconds = 0;    // wall time of Identify()
  int runs = 0;
  size_t samples = 0;  // window samples
  bool canal_state_estimated = false;
  uint64_t seed = 0;
  double window_start = 0;                // s, time of the window's first sample
  double window_seconds = 0;              // s, samples * dt
  std::vector<WashoutEstimate> washouts;  // per run (Data::washouts)
  int hac_lag = 0;                        // lags used in the coloured-residual correction
  std::vector<double> noise_ar;           // AR coefficients a_1..a_p of the noise model (empty: white)
  RemnantEstimate remnant;                // remnant model fitted to the final residual
  Quality quality;                        // flags of a suspect estimate (quality.h)
  RecordStart record_start;               // at rest or not, and what was done about it
  NoiseModelChoice noise_model;           // the noise model fitted, chosen, and why
  // --model given as a structure: its source ("built-in" or the file), and
  // notes on what was done with it (a motion channel dropped).
  std::string model_source;
  std::vector<std::string> notes;
  // A structure fitted by the general evaluator: its parameters in the
  // structure's order and names (params above then holds the seed's
  // parameters by role: the error channel's gain, lead and delay as K_v,
  // T_L, tau_v, the motion channel's as K_m, tau_m; read `structure` for
  // anything else).
  struct StructureEstimate {
    pilot::ModelStructure model;  // as fitted (without a dropped channel)
    std::vector<double> values, std_errors, std_errors_white;
  };
  std::optional<StructureEstimate> structure;
};

// Identifies the model. Throws InputError for bad input (e.g. multimodal
// requested with phi_w == 0). Thread safety: NLopt's RNG is global state
// (thread-local only if NLopt was built so); run identifications of one
// process sequentially when reproducibility matters.
Result Identify(const Data& data, const Options& options = {});
Result Identify(const std::vector<RunSignals>& runs, const Options& options = {});

// Model output for given parameters (rad), whole run, and per channel.
struct ModelOutput {
  std::vector<double> visual, motion, total;  // Hpv e, -Hpm phi_w, sum
};
ModelOutput SimulateModel(const Data& data, const pilot::PilotParams& p);

// The stages Identify() runs, as functions of their own: stages.h. The
// result's JSON text, table, writer and strict reader: result_io.h.

}  // namespace cybercue::ident
