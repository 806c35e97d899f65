#pragma once
// The experiment batch (cybercue experiment): for every subject and condition
// of a plan, simulate the repetitions (or read the recorded runs), average
// them sample by sample, identify the pilot model that fits the condition
// (visual without motion, multimodal otherwise) and keep every intermediate
// file; then the summary, the statistics, the figures and the report. Layout
// of the output folder, resume rules and formats: docs/experiment.md.
//
// The batch is put together from the unit (unit.h: a pure function of its
// inputs, plus the files it writes), the cache (cache.h: the input hash and
// the completion marker) and the scheduler (scheduler.h: the thread pool).
// The library prints nothing and runs no other program: progress and the
// figures are the caller's, through ExperimentOptions' callbacks (the
// `cybercue experiment` command draws the bar and runs the plotting script).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "cybercue/experiment/plan.h"
#include "cybercue/experiment/session_data.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::experiment {

// Summary columns after subject and condition, in this order.
// vaf_visual, vaf_motion: the channel alone; *_partial: what the channel adds
// to the other (ident::Vaf, docs/identification.md).
inline constexpr std::array<const char*, 14> kSummaryColumns = {"K_v",
                                                                "T_L",
                                                                "tau_v",
                                                                "K_m",
                                                                "tau_m",
                                                                "omega_nm",
                                                                "zeta_nm",
                                                                "vaf_total",
                                                                "vaf_visual",
                                                                "vaf_motion",
                                                                "vaf_visual_partial",
                                                                "vaf_motion_partial",
                                                                "rms_e",
                                                                "rms_u"};

// Columns of summary.csv after the values: flags (the codes, ';'-separated;
// UnitSummary::flags), error (a failed unit's, CSV-quoted) and flagged (0/1;
// last, so no row ends in an empty cell).
inline constexpr std::array<const char*, 3> kSummaryQualityColumns = {"flags", "error", "flagged"};

// One row of summary.csv. Parameters the unit's model does not have (K_m,
// tau_m, vaf_motion, vaf_*_partial of the visual model) are NaN ("nan" in the file).
struct UnitSummary {
  std::string subject, condition;
  std::array<double, kSummaryColumns.size()> values{};
  std::string model;    // "multimodal" | "visual"
  bool reused = false;  // finished earlier with the same inputs
  double seconds = 0;   // wall time of this unit (0 if reused)
  int runs = 0;
  double true_vaf_single_run = 0;  // simulated only: mean over runs of 1 - var(n)/var(u), %
  // Quality flags (QualityFlags, docs/experiment.md "Quality"): why this
  // unit's estimates are doubtful, each a short code without commas, e.g.
  // "at_bound:K_v", "low_vaf". Empty: not flagged.
  std::vector<std::string> flags;
  ident::Quality fit;  // the identifier's flags (ident.json "quality"; kept in unit.json)
  // A pilot-model file's parameters (--model FILE), by the file's names, in
  // its order; empty for the built-in models. summary.csv adds a column for
  // each name that is not one of kSummaryColumns (e.g. T_I for a lag).
  std::vector<std::pair<std::string, double>> model_params;
  // The unit failed (its error, one line); values are NaN and flags holds "failed".
  std::string error;
  bool flagged() const { return !flags.empty(); }
};

// Progress of the batch, reported through ExperimentOptions::progress.
struct ProgressEvent {
  enum class Kind {
    kStart,     // before the first unit: units, total_work
    kWork,      // work_done grew (a run simulated or read, an identification)
    kUnitDone,  // a unit finished (computed or reused): unit, units_done
    kFinish,    // after the last unit
  };
  Kind kind = Kind::kStart;
  int units = 0, units_done = 0;
  double total_work = 0, work_done = 0;  // a run = 1, an identification = kIdentifyWeight (unit.h)
  const UnitSummary* unit = nullptr;     // kUnitDone only
};

// What the after-summary hook did (the figures).
struct FiguresOutcome {
  bool written = false;
  std::string note;  // why not, if not (shown in report.md)
};

struct ExperimentOptions {
  std::string plan_file;
  std::string out_dir;
  std::string config_file;  // experiment config; empty: the shipped default
  int jobs = 0;             // worker threads; 0: all cores
  bool force = false;       // redo every unit even if finished and current
  // Base identifier options of every unit; model, window_start and seed are
  // set per unit (UnitIdentifyOptions). Every field is in the cache hash.
  // identify.min_vaf is the "low_vaf" threshold of the identifier's quality
  // flags and so of the report (one setting).
  ident::Options identify;
  // Reads a recorded .lcm host log as a run (the command supplies
  // transport::ReadHostLog); empty: a plan with .lcm runs is refused before
  // any work.
  std::function<io::RunData(const std::string& path)> read_host_log;
  // Reads a subject folder's session manifest (the command supplies one
  // built on session::ReadManifest); empty: recorded data is taken as it is,
  // without a session's checks (session_data.h).
  SessionReader read_session;
  // Analyse sessions that are not complete (the runs their manifests list).
  bool allow_incomplete = false;
  // Statistics over every unit (false) or over the units not flagged (true)
  // in report.md and stats.json's "parameters"; the other set is written too.
  bool exclude_flagged = false;
  // Progress, called from the worker threads but never two calls at once.
  std::function<void(const ProgressEvent&)> progress;
  // Called once summary.csv, stats.json and criterion.json are written and
  // before report.md (the command draws the figures there). Empty: no
  // figures, note "figures skipped".
  std::function<FiguresOutcome(const std::string& out_dir)> after_summary;
};

struct ExperimentResult {
  Plan plan;
  std::vector<UnitSummary> units;  // plan order
  int reused = 0;
  double seconds = 0;        // wall time of the batch (units only)
  double total_seconds = 0;  // including statistics, figures, report
  bool figures_written = false;
  std::string figures_note;   // why not, if not
  SessionCheck sessions;      // what the session manifests said (recorded data)
  int failed = 0;             // units that failed (their error in UnitSummary::error)
  double window_start = 0;    // s, the identification's (and rms_e's) measurement window
  double window_seconds = 0;  // s
  std::string axis = "roll";  // the experiment config's `axis`
};

// Runs everything; throws InputError for bad input (before any work for plan
// and session errors). A unit that fails while running (its runs refused,
// the identifier throws) does not stop the others: it is a summary row with
// its error and the flag "failed", and the outputs are still written
// (ExperimentResult::failed counts them).
ExperimentResult RunExperiment(const ExperimentOptions& options);

// Sample-by-sample mean of runs of equal length, sample times and forcing
// functions (InputError otherwise). t, ft, fd are the first run's. The
// identifier's averaging (ident::AverageRuns, ident/runs.h), kept under its
// experiment name.
io::RunData AverageRuns(const std::vector<io::RunData>& runs);

// RMS over samples [begin, end) (units of x).
double Rms(const std::vector<double>& x, size_t begin);

}  // namespace cybercue::experiment
