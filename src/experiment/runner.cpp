#include "cybercue/experiment/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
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

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

using io::ReadFileBytes;

// Counts the work and hands events to the caller's callback one at a time.
class ProgressReporter {
 public:
  ProgressReporter(const std::function<void(const ProgressEvent&)>& cb, int units, double total) : cb_(cb) {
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
                       const WorkCallback& work) {
  const std::string dir = UnitDir(options.out_dir, u);
  const std::string marker = (fs::path(dir) / "unit.json").string();
  const uint64_t hash = UnitInputHash(setup, u);
  if (!options.force) {
    if (auto done = LoadFinishedUnit(marker, hash)) {
      done->subject = u.subject;
      done->condition = u.condition.name;
      done->flags = QualityFlags(done->fit);
      work((u.pilot ? setup.repetitions : static_cast<int>(u.files.size())) + kIdentifyWeight);
      return *done;
    }
  }
  fs::create_directories(dir);
  fs::remove(marker);  // stale or forced: the unit is unfinished until rewritten
  std::vector<std::string> run_files;
  std::vector<uint64_t> seeds;
  const UnitSummary s = RunUnit(setup, u, dir, work, &run_files, &seeds);
  WriteUnitMarker(marker, hash, u, s, run_files, seeds, UnitIdentifyOptions(setup, u).seed);
  return s;
}

// The row of a unit that failed: NaN values, the error, flag "failed".
UnitSummary FailedUnit(const Unit& u, const std::string& error) {
  UnitSummary s;
  s.subject = u.subject;
  s.condition = u.condition.name;
  s.model = washout::IsNoMotion(u.condition) ? "visual" : "multimodal";
  s.values.fill(std::numeric_limits<double>::quiet_NaN());
  s.true_vaf_single_run = std::numeric_limits<double>::quiet_NaN();
  s.error = error;
  for (char& c : s.error)
    if (c == '\n' || c == '\r') c = ' ';
  s.flags = {"failed"};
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
  ExperimentResult result;
  // Session data: the config it was flown with, and its runs as the
  // manifests list them (before the plan, which needs the config).
  result.sessions = CheckSessions(PlanDataDir(options.plan_file), options.read_session, options.config_file,
                                  options.allow_incomplete);
  const std::string cfg_file = !result.sessions.config_file.empty() ? result.sessions.config_file
                               : options.config_file.empty()        ? config::DefaultTaskFile()
                                                                    : options.config_file;
  const config::TaskConfig cfg = config::LoadTaskConfig(cfg_file);
  result.plan = LoadPlan(options.plan_file, cfg);  // every plan error before any work
  result.axis = cfg.axis;
  result.window_start =
      options.identify.window_start_explicit ? options.identify.window_start : cfg.task.duration - cfg.task.window;
  // (An explicit start may come with shorter runs: the length is then the runs'.)
  result.window_seconds =
      options.identify.window_start_explicit ? std::numeric_limits<double>::quiet_NaN() : cfg.task.window;
  const Plan& plan = result.plan;
  if (!options.read_host_log)
    for (const auto& u : plan.units)
      for (const auto& f : u.files)
        if (fs::path(f).extension() == ".lcm")
          throw InputError(f +
                           ": an LCM host log, and no host-log reader was given "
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
      const Unit& u = plan.units[i];
      UnitSummary& s = result.units[i];
      double reported = 0;
      const WorkCallback work = [&](double w) {
        reported += w;
        progress.Work(w);
      };
      try {
        s = CachedUnit(setup, options, u, work);
      } catch (const std::exception& e) {
        // One unit's failure is that unit's row; the rest still run.
        s = FailedUnit(u, e.what());
        progress.Work(UnitWork(plan, u) - reported);
      }
      if (const auto it = result.sessions.flags.find({u.subject, u.condition.name}); it != result.sessions.flags.end())
        s.flags.insert(s.flags.end(), it->second.begin(), it->second.end());
      progress.UnitDone(s);
    });
  } catch (...) {
    progress.Finish();
    throw;
  }
  progress.Finish();
  result.seconds = Seconds(t_start, Clock::now());
  for (const auto& u : result.units) {
    result.reused += u.reused ? 1 : 0;
    result.failed += u.error.empty() ? 0 : 1;
  }

  // Outputs.
  const fs::path out(options.out_dir);
  WriteSummaryCsv((out / "summary.csv").string(), result.units);
  const auto stats = ComputeStats(plan, result.units, options.exclude_flagged);
  const auto other = ComputeStats(plan, result.units, !options.exclude_flagged);
  WriteStatsJson((out / "stats.json").string(), plan, result.units, stats, other, options.exclude_flagged);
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
  WriteReport((out / "report.md").string(), options, result, stats, other, figures);
  return result;
}

}  // namespace cybercue::experiment
