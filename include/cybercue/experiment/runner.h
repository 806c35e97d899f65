#pragma once
// The experiment batch (cybercue experiment): for every subject and condition
// of a plan, simulate the repetitions (or read the recorded runs), average
// them sample by sample, identify the pilot model that fits the condition
// (visual without motion, multimodal otherwise) and keep every intermediate
// file; then the summary, the statistics, the figures and the report. Layout
// of the output folder, resume rules and formats: docs/experiment.md.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "cybercue/experiment/plan.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::experiment {

struct ExperimentOptions {
  std::string plan_file;
  std::string out_dir;
  std::string config_file;  // experiment config; empty: the shipped default
  int jobs = 0;             // worker threads; 0: all cores
  bool force = false;       // redo every unit even if finished and current
  bool figures = true;      // run the plotting script
  std::string python;       // interpreter; empty: $CYBERCUE_PYTHON, /usr/bin/python3, python3
  std::string plot_script;  // empty: $CYBERCUE_PLOT_SCRIPT, else scripts/plot_experiment.py
                            // of the source tree
  int progress = -1;        // -1: bar on a terminal, lines otherwise; 0: none; 1: lines; 2: bar
};

// Summary columns after subject and condition, in this order.
// vaf_visual, vaf_motion: the channel alone; *_partial: what the channel adds
// to the other (ident::Vaf, docs/identification.md).
inline constexpr std::array<const char*, 14> kSummaryColumns = {
    "K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm",
    "vaf_total", "vaf_visual", "vaf_motion", "vaf_visual_partial", "vaf_motion_partial",
    "rms_e", "rms_u"};

// One row of summary.csv. Parameters the unit's model does not have (K_m,
// tau_m, vaf_motion, vaf_*_partial of the visual model) are NaN ("nan" in the file).
struct UnitSummary {
  std::string subject, condition;
  std::array<double, kSummaryColumns.size()> values{};
  std::string model;      // "multimodal" | "visual"
  bool reused = false;    // finished earlier with the same inputs
  double seconds = 0;     // wall time of this unit (0 if reused)
  int runs = 0;
  double true_vaf_single_run = 0;  // simulated only: mean over runs of 1 - var(n)/var(u), %
};

struct ExperimentResult {
  Plan plan;
  std::vector<UnitSummary> units;  // plan order
  int reused = 0;
  double seconds = 0;              // wall time of the batch (units only)
  double total_seconds = 0;        // including statistics, figures, report
  bool figures_written = false;
  std::string figures_note;        // why not, if not
};

// Runs everything; throws InputError for bad input (before any work for plan
// errors) and std::runtime_error for failures while running.
ExperimentResult RunExperiment(const ExperimentOptions& options);

// Sample-by-sample mean of runs of equal length, sample times and forcing
// functions (InputError otherwise). t, ft, fd are the first run's.
io::RunData AverageRuns(const std::vector<io::RunData>& runs);

// RMS over samples [begin, end) (units of x).
double Rms(const std::vector<double>& x, size_t begin);

}  // namespace cybercue::experiment
