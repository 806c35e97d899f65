// cybercue experiment: the seed's experiment end to end (docs/experiment.md).
// Simulated or recorded subjects x conditions x repetitions -> averaged runs
// -> identified pilot models -> summary.csv, stats.json, figures, report.md.
// The batch is the library's (experiment/runner.h); what is terminal or
// process business lives here: the progress bar or lines on stderr, the
// plotting script (run with std::system) and the LCM host-log reader.
#ifdef HAVE_CYBERCUE_EXPERIMENT
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "command.h"
#include "cybercue/experiment/runner.h"
#include "ident_inputs.h"
#ifdef HAVE_CYBERCUE_TRANSPORT
#include "cybercue/io/text.h"
#include "cybercue/transport/host_log.h"
#endif
#ifdef HAVE_CYBERCUE_SESSION
#include "cybercue/session/manifest.h"
#endif

namespace cybercue::app {
namespace {
namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

struct ExperimentCommand {
  experiment::ExperimentOptions run;
  IdentInputs ident;        // the identifier's options, as `identify` takes them
  bool figures = true;      // run the plotting script
  std::string python;       // interpreter; empty: $CYBERCUE_PYTHON, /usr/bin/python3, python3
  std::string plot_script;  // empty: $CYBERCUE_PLOT_SCRIPT, else scripts/plot_experiment.py of the source tree
  int progress = -1;        // -1: bar on a terminal, lines otherwise; 0: none; 1: lines; 2: bar
};

// Progress on stderr: a bar with elapsed time and ETA on a terminal, plain
// lines otherwise. The library calls it one event at a time.
class Progress {
 public:
  explicit Progress(int mode) {
    if (mode < 0) mode = isatty(fileno(stderr)) ? 2 : 1;
    mode_ = mode;
    start_ = Clock::now();
  }
  void On(const experiment::ProgressEvent& e) {
    using K = experiment::ProgressEvent::Kind;
    units_ = e.units;
    units_done_ = e.units_done;
    total_ = e.total_work;
    done_ = e.work_done;
    switch (e.kind) {
      case K::kStart:
        start_ = Clock::now();
        break;
      case K::kWork:
        if (mode_ == 2) DrawBar("");
        break;
      case K::kUnitDone:
        UnitDone(*e.unit);
        break;
      case K::kFinish:
        if (mode_ == 2) std::fprintf(stderr, "\n");
        break;
    }
  }
  void Note(const std::string& s) {
    if (mode_ == 0) return;
    if (mode_ == 2) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "experiment: %s\n", s.c_str());
  }

 private:
  void UnitDone(const experiment::UnitSummary& u) {
    if (mode_ == 1) {
      std::fprintf(stderr, "experiment: %d/%d %s/%s %s%s\n", units_done_, units_, u.subject.c_str(),
                   u.condition.c_str(),
                   !u.error.empty() ? "FAILED (error below)"
                   : u.reused       ? "up to date, skipped"
                                    : "done",
                   u.reused || !u.error.empty() ? "" : (" in " + Fixed(u.seconds, 1) + " s, ETA " + Eta()).c_str());
      std::fflush(stderr);
    } else if (mode_ == 2) {
      DrawBar(u.subject + "/" + u.condition);
    }
  }
  static std::string Fixed(double v, int digits) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
  }
  std::string Eta() const {
    if (done_ <= 0) return "--:--";
    const double el = Seconds(start_, Clock::now());
    const double rem = el * (total_ - done_) / done_;
    const int s = static_cast<int>(std::lround(std::max(0.0, rem)));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%d:%02d", s / 60, s % 60);
    return buf;
  }
  void DrawBar(const std::string& last) {
    constexpr int kWidth = 30;
    const double f = total_ > 0 ? std::min(1.0, done_ / total_) : 1.0;
    const int fill = static_cast<int>(f * kWidth);
    std::string bar(static_cast<size_t>(fill), '#');
    bar += std::string(static_cast<size_t>(kWidth - fill), '.');
    std::fprintf(stderr, "\r\033[K[%s] %3.0f%%  %d/%d units  elapsed %.0f s  ETA %s  %s", bar.c_str(), 100 * f,
                 units_done_, units_, Seconds(start_, Clock::now()), Eta().c_str(), last.c_str());
    std::fflush(stderr);
  }

  int mode_ = 1;
  int units_ = 0, units_done_ = 0;
  double total_ = 0, done_ = 0;
  Clock::time_point start_;
};

std::string DefaultPython() {
  if (const char* e = std::getenv("CYBERCUE_PYTHON"); e && *e) return e;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";  // Debian's, with matplotlib
  return "python3";
}

std::string DefaultPlotScript() {
  if (const char* e = std::getenv("CYBERCUE_PLOT_SCRIPT"); e && *e) return e;
  return (fs::path(CYBERCUE_SOURCE_CONFIG_DIR).parent_path() / "scripts" / "plot_experiment.py").string();
}

// The figures: scripts/plot_experiment.py on the output folder.
experiment::FiguresOutcome PlotFigures(const ExperimentCommand& c, const std::string& out_dir) {
  experiment::FiguresOutcome f;
  if (!c.figures) {
    f.note = "figures skipped (--no-figures)";
    return f;
  }
  const std::string py = c.python.empty() ? DefaultPython() : c.python;
  const std::string script = c.plot_script.empty() ? DefaultPlotScript() : c.plot_script;
  if (!fs::exists(script)) {
    f.note = "plot script not found: " + script;
    return f;
  }
  const std::string cmd = io::ShellQuote(py) + " " + io::ShellQuote(script) + " " + io::ShellQuote(out_dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    f.note = "plot script failed (exit " + std::to_string(rc) + "): " + cmd;
  else
    f.written = true;
  return f;
}

#ifdef HAVE_CYBERCUE_SESSION
// A subject folder's session.json (written by `cybercue session`) as the
// experiment checks it (experiment/session_data.h).
std::optional<experiment::SessionRecord> ReadSession(const std::string& subject_dir) {
  const fs::path file = fs::path(subject_dir) / experiment::kSessionManifest;
  if (!fs::exists(file)) return std::nullopt;
  const session::Manifest m = session::ReadManifest(file.string());
  experiment::SessionRecord r;
  r.manifest = file.string();
  r.mode = m.mode;
  r.complete = m.complete;
  r.in_progress = m.in_progress.has_value();
  for (const auto& in : m.inputs)
    if (in.role == "config") {
      r.config_file = in.file;
      r.config_hash = in.hash;
    }
  if (r.config_hash.empty()) throw InputError(r.manifest + ": inputs: no 'config' entry");
  auto flag = [&r](const std::string& condition, const char* code) {
    auto& f = r.flags[condition];
    if (std::find(f.begin(), f.end(), code) == f.end()) f.push_back(code);
  };
  for (const auto& run : m.runs)
    if (run.kind == session::kMeasurement) {
      r.measurement.push_back({run.condition, run.index, run.files});
      if (run.synthetic_stick) flag(run.condition, experiment::kFlagSyntheticStick);
    }
  for (const auto& t : m.training)
    if (t.max_runs_without_asymptote) flag(t.condition, experiment::kFlagTrainingWithoutAsymptote);
  return r;
}
#endif

int RunExperimentCommand(const ExperimentCommand& c) {
  experiment::ExperimentOptions o = c.run;
  o.identify = c.ident.Apply(o.identify);
#ifdef HAVE_CYBERCUE_SESSION
  o.read_session = ReadSession;
#endif
  auto progress = std::make_shared<Progress>(c.progress);
  o.progress = [progress](const experiment::ProgressEvent& e) { progress->On(e); };
  o.after_summary = [&c, progress](const std::string& out_dir) {
    auto f = PlotFigures(c, out_dir);
    if (c.figures && !f.note.empty()) progress->Note(f.note);
    return f;
  };
#ifdef HAVE_CYBERCUE_TRANSPORT
  o.read_host_log = [](const std::string& path) { return transport::ReadHostLog(path); };
#endif
  const auto r = experiment::RunExperiment(o);
  std::printf("experiment: %zu units (%d up to date, reused) in %.1f s; total %.1f s\n", r.units.size(), r.reused,
              r.seconds, r.total_seconds);
  std::printf("experiment: wrote %s/summary.csv, stats.json, report.md%s\n", o.out_dir.c_str(),
              r.figures_written ? ", figures/*.png" : "");
  if (!r.figures_note.empty()) std::printf("experiment: %s\n", r.figures_note.c_str());
  // A unit that failed is named with its error (also in summary.csv and
  // report.md, beside the other units' results) and the exit is non-zero.
  for (const auto& u : r.units)
    if (!u.error.empty())
      std::fprintf(stderr, "cybercue: error: %s/%s: %s\n", u.subject.c_str(), u.condition.c_str(), u.error.c_str());
  if (r.failed > 0) {
    std::fprintf(stderr, "cybercue: error: %d of %zu units failed; the others are in %s/summary.csv\n", r.failed,
                 r.units.size(), o.out_dir.c_str());
    return 1;
  }
  return 0;
}

Registrar experiment_command{
    "experiment", "Run an experiment plan: simulate or read runs, average, identify, statistics, figures, report",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<ExperimentCommand>();
      sub.add_option("--plan", o->run.plan_file, "Plan YAML (conditions, repetitions, seed, subjects | data)")
          ->required();
      sub.add_option("--out", o->run.out_dir, "Output folder (created; resumable)")->required();
      sub.add_option("--jobs", o->run.jobs, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
      sub.add_flag("--force", o->run.force, "Redo every subject/condition, even if finished and up to date");
      sub.add_option("--config", o->run.config_file,
                     "Task file (default: the one session data was flown with, from its "
                     "session.json; else the shipped config/roll-tracking.yaml). With session "
                     "data, a file whose bytes differ from the session's is refused");
      sub.add_flag("--allow-incomplete", o->run.allow_incomplete,
                   "Analyse session data whose session is not complete (the runs its "
                   "session.json lists)");
      o->ident.AddOptions(sub, true);
      sub.add_flag("--exclude-flagged", o->run.exclude_flagged,
                   "Statistics over the units not flagged (default: over all units; report.md "
                   "and stats.json give the other set too)");
      sub.add_flag(
          "--no-figures", [o](int64_t) { o->figures = false; }, "Do not run scripts/plot_experiment.py");
      sub.add_option("--python", o->python,
                     "Python for the figures (default: $CYBERCUE_PYTHON, /usr/bin/python3, python3)");
      sub.add_option("--progress", o->progress, "Progress: -1 auto (bar on a terminal), 0 none, 1 lines, 2 bar")
          ->check(CLI::Range(-1, 2))
          ->capture_default_str();
      return [o] { return RunExperimentCommand(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
#endif  // HAVE_CYBERCUE_EXPERIMENT
