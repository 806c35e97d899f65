#pragma once
// One unit of the experiment batch (one subject in one condition):
//   SimulateRepetition  one repetition of a simulated subject -> its run rows
//                       (pure: no files, no output; the seed is RunSeed's);
//   AnalyzeUnit         the unit's runs -> checks, average, identified model,
//                       describing functions, summary row (pure);
//   RunUnit             both, with the unit's files written (pilot.yaml,
//                       rep<N>.csv, average.csv, ident.json, frf.csv,
//                       model_bode.csv; docs/experiment.md). The completion
//                       marker unit.json and the decision to skip a finished
//                       unit are the cache's (cache.h); the threads are the
//                       scheduler's (scheduler.h).
// Offline only.
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cybercue/experiment/plan.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/task/roll_tracking_task.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::experiment {

// Reads one recorded run file (a run CSV, or what the app's host-log reader
// accepts).
using RunFileReader = std::function<io::RunData(const std::string& path)>;

// Everything a unit's result depends on besides the Unit itself. Pointers
// are not owned and outlive the batch.
struct UnitSetup {
  const config::TaskConfig* cfg = nullptr;
  const task::MotionSetup* motion = nullptr;  // as `cybercue simulate` without --platform/--washout
  // The plan's washouts: chain file -> the motion setup flying it.
  const std::map<std::string, task::MotionSetup>* chain_motions = nullptr;
  // u's motion: its washouts entry, else `motion`.
  const task::MotionSetup& MotionFor(const Unit& u) const {
    if (!u.washout_file.empty() && chain_motions)
      if (const auto it = chain_motions->find(u.washout_file); it != chain_motions->end()) return it->second;
    return *motion;
  }
  // u's task: its condition's settings (controlled element, forcing), else the config's.
  const task::TaskParams& TaskFor(const Unit& u) const { return u.settings ? u.settings->task : cfg->task; }
  uint64_t seed = 1;            // the plan's master seed
  int repetitions = 0;          // the plan's (simulated subjects)
  ident::Options identify;      // base options (UnitIdentifyOptions)
  std::string config_bytes;     // experiment config and platform file bytes (hash)
  RunFileReader read_host_log;  // .lcm runs; empty: refused
};

// A unit's flag codes from the identifier's quality flags (ident/quality.h):
// "at_bound:<p>", "near_bound:<p>", "nonfinite_se:<p>" for each parameter
// listed, and "low_vaf".
std::vector<std::string> QualityFlags(const ident::Quality& q);

// The identifier options of a unit: the base with the model the condition
// fits (visual without motion, multimodal otherwise), the window start of
// the config (duration - window), the run length and forcing of the unit's
// task and the unit's IdentifySeed.
ident::Options UnitIdentifyOptions(const UnitSetup& setup, const Unit& u);

// One repetition (1-based) of a simulated unit, flown by u.pilot with the
// remnant seeded by RunSeed(seed, subject, condition, repetition).
struct Repetition {
  int index = 0;
  uint64_t seed = 0;
  std::vector<task::RunRow> rows;
  double true_vaf = 0;  // %, 1 - var(remnant)/var(u) over the window
};
Repetition SimulateRepetition(const UnitSetup& setup, const Unit& u, int repetition);

// A unit's runs analysed. names: for messages (one per run).
struct UnitAnalysis {
  io::RunData average;
  ident::Data data;  // the identifier's input (the average)
  ident::Result result;
  std::vector<ident::FrfPoint> frf;
  UnitSummary summary;  // values, model, runs (true_vaf_single_run NaN, seconds 0)
};
// Every run must have the config's length (or, without an explicit window
// start, hold at least the measurement window: ident::ApplyRecordWindow) and
// one washout; then
// the sample-by-sample average (ident::AverageRuns), the identification and
// the describing functions. Throws InputError naming the file.
UnitAnalysis AnalyzeUnit(const UnitSetup& setup, const Unit& u, const std::vector<io::RunData>& runs);

// Reads a recorded run: .lcm through setup.read_host_log, anything else with
// io::ReadRunCsv.
io::RunData ReadRunFile(const UnitSetup& setup, const std::string& path);

// Called with units of work done (a simulated or read run = 1, an
// identification = kIdentifyWeight), for progress.
using WorkCallback = std::function<void(double work)>;
inline constexpr double kIdentifyWeight = 4.0;  // measured ratio, rounded

// The unit with its files, in dir (created). Returns the summary with
// seconds and true_vaf_single_run set; run_files and seeds get what the
// marker records (file names of simulated runs, paths of recorded ones).
UnitSummary RunUnit(const UnitSetup& setup, const Unit& u, const std::string& dir, const WorkCallback& work,
                    std::vector<std::string>* run_files, std::vector<uint64_t>* seeds);

// The unit's folder in an output folder: OUT/units/<subject>/<condition>.
std::string UnitDir(const std::string& out_dir, const Unit& u);

}  // namespace cybercue::experiment
