#include "cybercue/experiment/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "cybercue/error.h"
#include "cybercue/experiment/cache.h"
#include "cybercue/experiment/report.h"
#include "cybercue/experiment/scheduler.h"
#include "cybercue/experiment/unit.h"
#include "cybercue/ident/runs.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

using io::ReadFileBytes;

// Counts the work and hands events to the caller's callback one at a time.
class ProgressReporter {
 public:
  ProgressReporter(const std::function<void(const ProgressEvent&)>& cb, int units, double total)
      : cb_(cb) {
    ev_.units = units;
    ev_.total_work = total;
  }
  void Start() { Emit(ProgressEvent::Kind::kStart, nullptr); }
  void Work(double w) {
    std::lock_guard<std::mutex> lock(mu_);
    ev_.work_done += w;
    EmitLocked(ProgressEvent::Kind::kWork, nullptr);
  }
  void UnitDone(const UnitSummary& u) {
    std::lock_guard<std::mutex> lock(mu_);
    ++ev_.units_done;
    EmitLocked(ProgressEvent::Kind::kUnitDone, &u);
  }
  void Finish() { Emit(ProgressEvent::Kind::kFinish, nullptr); }

 private:
  void Emit(ProgressEvent::Kind k, const UnitSummary* u) {
    std::lock_guard<std::mutex> lock(mu_);
    EmitLocked(k, u);
  }
  void EmitLocked(ProgressEvent::Kind k, const UnitSummary* u) {
    if (!cb_) return;
    ev_.kind = k;
    ev_.unit = u;
    cb_(ev_);
    ev_.unit = nullptr;
  }
  const std::function<void(const ProgressEvent&)>& cb_;
  ProgressEvent ev_;
  std::mutex mu_;
};

double UnitWork(const Plan& plan, const Unit& u) {
  return (u.pilot ? plan.repetitions : static_cast<int>(u.files.size())) + kIdentifyWeight;
}

// One unit through the cache: reused when its marker is current, else run
// and marked finished.
UnitSummary CachedUnit(const UnitSetup& setup, const ExperimentOptions& options, const Unit& u,
                       ProgressReporter& progress) {
  const std::string dir = UnitDir(options.out_dir, u);
  const std::string marker = (fs::path(dir) / "unit.json").string();
  const uint64_t hash = UnitInputHash(setup, u);
  if (!options.force) {
    if (auto done = LoadFinishedUnit(marker, hash)) {
      done->subject = u.subject;
      done->condition = u.condition.name;
      progress.Work((u.pilot ? setup.repetitions : static_cast<int>(u.files.size())) + kIdentifyWeight);
      return *done;
    }
  }
  fs::create_directories(dir);
  fs::remove(marker);  // stale or forced: the unit is unfinished until rewritten
  std::vector<std::string> run_files;
  std::vector<uint64_t> seeds;
  const UnitSummary s =
      RunUnit(setup, u, dir, [&](double w) { progress.Work(w); }, &run_files, &seeds);
  WriteUnitMarker(marker, hash, u, s, run_files, seeds, UnitIdentifyOptions(setup, u).seed);
  return s;
}

}  // namespace

double Rms(const std::vector<double>& x, size_t begin) {
  double acc = 0;
  for (size_t k = begin; k < x.size(); ++k) acc += x[k] * x[k];
  return std::sqrt(acc / static_cast<double>(x.size() - begin));
}

io::RunData AverageRuns(const std::vector<io::RunData>& runs) { return ident::AverageRuns(runs); }

ExperimentResult RunExperiment(const ExperimentOptions& options) {
  const auto t_start = Clock::now();
  if (options.out_dir.empty()) throw InputError("--out: empty");
  const std::string cfg_file =
      options.config_file.empty() ? config::DefaultTaskFile() : options.config_file;
  const config::TaskConfig cfg = config::LoadTaskConfig(cfg_file);
  ExperimentResult result;
  result.plan = LoadPlan(options.plan_file, cfg);  // every plan error before any work
  const Plan& plan = result.plan;
  if (!options.read_host_log)
    for (const auto& u : plan.units)
      for (const auto& f : u.files)
        if (fs::path(f).extension() == ".lcm")
          throw InputError(f + ": an LCM host log, and no host-log reader was given "
                               "(ExperimentOptions::read_host_log)");
  fs::create_directories(options.out_dir);
  io::WriteTextFile((fs::path(options.out_dir) / "plan.yaml").string(), ReadFileBytes(options.plan_file));

  UnitSetup setup;
  setup.cfg = &cfg;
  setup.seed = plan.seed;
  setup.repetitions = plan.repetitions;
  setup.identify = options.identify;
  setup.read_host_log = options.read_host_log;
  setup.config_bytes = ReadFileBytes(cfg.file);
  if (!cfg.platform_file.empty()) setup.config_bytes += "\nplatform:" + ReadFileBytes(cfg.platform_file);
  const task::MotionSetup motion = config::LoadMotionSetup(cfg, "", "");
  setup.motion = &motion;
  std::map<std::string, task::MotionSetup> chain_motions;
  for (const auto& [condition, f] : plan.washouts) chain_motions.emplace(f, config::LoadMotionSetup(cfg, "", f));
  setup.chain_motions = &chain_motions;

  double total_work = 0;
  for (const auto& u : plan.units) total_work += UnitWork(plan, u);
  ProgressReporter progress(options.progress, static_cast<int>(plan.units.size()), total_work);
  progress.Start();
  result.units.resize(plan.units.size());
  try {
    RunParallel(plan.units.size(), options.jobs, [&](size_t i) {
      result.units[i] = CachedUnit(setup, options, plan.units[i], progress);
      progress.UnitDone(result.units[i]);
    });
  } catch (...) {
    progress.Finish();
    throw;
  }
  progress.Finish();
  result.seconds = Seconds(t_start, Clock::now());
  for (const auto& u : result.units) result.reused += u.reused ? 1 : 0;

  // Outputs.
  const fs::path out(options.out_dir);
  WriteSummaryCsv((out / "summary.csv").string(), result.units);
  const auto stats = ComputeStats(plan, result.units);
  WriteStatsJson((out / "stats.json").string(), plan, stats);
  WriteCriterionJson((out / "criterion.json").string(), cfg, plan);

  if (options.after_summary) {
    const FiguresOutcome f = options.after_summary(options.out_dir);
    result.figures_written = f.written;
    result.figures_note = f.note;
  } else {
    result.figures_note = "figures skipped";
  }
  std::vector<std::string> figures;
  const fs::path figdir = out / "figures";
  if (fs::is_directory(figdir)) {
    for (const auto& e : fs::directory_iterator(figdir))
      if (e.path().extension() == ".png") figures.push_back("figures/" + e.path().filename().string());
    std::sort(figures.begin(), figures.end());
  }
  result.total_seconds = Seconds(t_start, Clock::now());
  WriteReport((out / "report.md").string(), options, result, stats, figures);
  return result;
}

}  // namespace cybercue::experiment
