#include "cybercue/session/protocol.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <filesystem>
#include <set>

#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/io/number.h"
#include "cybercue/io/schema.h"
#include "cybercue/io/text.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/stick/stick_profile.h"

namespace cybercue::session {

std::string WhyNotAnalysable(const AnalysisWindow& w) {
  const std::string cfg = w.config_file;
  if (w.run_length_s + 1e-9 < w.duration_s)
    return io::FormatNumber(w.run_length_s, io::General(6)) +
           " s is shorter than the experiment config's run (duration_s " +
           io::FormatNumber(w.duration_s, io::General(6)) + " s in " + cfg +
           "); the identifier refuses a run shorter than its config's";
  // The window `experiment` takes: from t = duration_s - measurement_window_s
  // (rounded up to a tick, as ident::PrepareData does) to the run's end.
  const double start = w.duration_s - w.window_s;
  const long n = std::lround(w.run_length_s / w.dt);
  const long begin = std::max(0L, static_cast<long>(std::ceil(start / w.dt - 1e-6)));
  const long nw = n - begin;
  if (nw < w.min_window_samples)
    return io::FormatNumber(w.run_length_s, io::General(6)) + " s runs leave " + std::to_string(nw) +
           " samples in the measurement window (t = " + io::FormatNumber(start, io::General(6)) + " .. " +
           io::FormatNumber(w.run_length_s, io::General(6)) + " s: measurement_window_s " +
           io::FormatNumber(w.window_s, io::General(6)) + " of " + cfg + "); the identifier needs at least " +
           std::to_string(w.min_window_samples) + " (" + io::FormatNumber(w.min_window_samples * w.dt, io::General(6)) +
           " s at this rate)";
  const double T = static_cast<double>(nw) * w.dt;
  for (double om : w.omega) {
    const double periods = om * T / (2.0 * std::numbers::pi);
    if (std::fabs(periods - std::round(periods)) > 1e-3) {
      const double common = ident::ForcingCommonPeriod(w.omega);
      return io::FormatNumber(w.run_length_s, io::General(6)) + " s runs give a measurement window of " +
             io::FormatNumber(T, io::General(6)) + " s (t = " + io::FormatNumber(start, io::General(6)) + " .. " +
             io::FormatNumber(w.run_length_s, io::General(6)) + " s), which holds " +
             io::FormatNumber(periods, io::General(6)) + " periods of the forcing sine at " +
             io::FormatNumber(om, io::General(6)) +
             " rad/s, not a whole number; the window must be a multiple of the forcing's common period " +
             io::FormatNumber(common, io::General(6)) + " s (forcing.base_period_s and measurement_window_s in " + cfg +
             "), and run_length_s equal to its duration_s";
    }
  }
  return "";
}

const io::Schema<Protocol>& ProtocolSchema() {
  using P = Protocol;
  static const io::Schema<Protocol> s = [] {
    io::Schema<Protocol> x;
    x.Declared({"conditions", "list of names", "", "required", ">= 1, each once",
                "condition names of the task file, or `k<K>-w<omega>`"});
    x.Declared({"order", "list of names", "", "the subject's Latin-square row", "a permutation of `conditions`",
                "the order every subject flies"});
    x.Declared({"subject_index", "integer", "", "the subject's index in the data folder", ">= 0",
                "picks the Latin-square row (see *Order*)"});
    x.Integer<int>(
        "training.min_runs", [](P& p) -> int& { return p.training.min_runs; }, {}, io::Range::Closed(1, 1000),
        "training runs per condition at least; <= `max_runs`");
    x.Integer<int>(
        "training.max_runs", [](P& p) -> int& { return p.training.max_runs; }, {}, io::Range::Closed(1, 1000),
        "training runs per condition at most");
    x.Integer<int>(
        "training.asymptote.last", [](P& p) -> int& { return p.training.last; }, {}, io::Range::Closed(2, 1000),
        "the asymptote rule looks at the last L training scores; L <= `max_runs` when `min_runs` < `max_runs`");
    x.Number<double>(
        "training.asymptote.change_pct", [](P& p) -> double& { return p.training.change_pct; }, "%", {},
        io::Range{0.0, 1000.0, true, false},
        "training stops early, after `min_runs`, once those L scores spread by less than this % of "
        "their mean");
    x.Integer<int>(
        "measurement_runs", [](P& p) -> int& { return p.measurement_runs; }, {}, io::Range::Closed(1, 1000),
        "measurement runs per condition (the seed uses 5)");
    x.Number<double>(
        "run_length_s", [](P& p) -> double& { return p.run_length_s; }, "s", {}, io::Range{0.0, 3600.0, true, false},
        "seconds of tracking per run: a whole number of ticks, and analysable (see *Analysable by "
        "construction*): with the shipped task file exactly 90 s, or 8.08 s plus a whole number of "
        "81.92 s periods. The seed uses 90");
    x.Number<double>(
        "break_s", [](P& p) -> double& { return p.break_s; }, "s", {}, io::Range::Closed(0.0, 3600.0),
        "rest after each run's score");
    x.Declared({"stick_profile", "path", "", "required unless `--pilot`", "",
                "the cockpit's stick profile. It is checked as the cockpit reads it (`stick::LoadStickProfile`), "
                "so a bad value is found before the subject sits down, and hashed into the manifest"});
    x.Number<double>(
        "countdown_s", [](P& p) -> double& { return p.countdown_s; }, "s", 5.0, io::Range::Closed(0.0, 600.0),
        "countdown before each run");
    x.Number<double>(
        "score_s", [](P& p) -> double& { return p.score_s; }, "s", 5.0, io::Range::Closed(0.0, 600.0),
        "how long the score is shown before the break");
    x.Declared({"config", "path", "", "the shipped `config/roll-tracking.yaml`", "",
                "the task file (`--config` overrides it)"});
    x.Declared(
        {"platform", "path", "", "the task file's `platform`", "", "the platform file (`--platform` overrides it)"});
    x.Integer<uint64_t>(
        "seed", [](P& p) -> uint64_t& { return p.seed; }, 1, io::Range::NonNegative(),
        "master seed of the simulated pilot's remnant");
    x.Bool(
        "blind", [](P& p) -> bool& { return p.blind; }, false,
        "`true`: condition names are not sent to the pilot station (see *Blind*)");
    return x;
  }();
  return s;
}

Protocol LoadProtocol(const std::string& file, const ProtocolOptions& o) {
  const io::Schema<Protocol>& schema = ProtocolSchema();
  io::YamlMap root = io::YamlMap::LoadFile(file);
  Protocol p;
  p.file = file;

  // Files first: the conditions are resolved in the experiment config.
  if (!o.config.empty()) {
    p.config = o.config;
    if (root.Has("config")) root.Raw("config");  // overridden by --config
  } else if (root.Has("config")) {
    p.config = io::ResolveRelative(root.String("config"), file);
  }
  if (!o.platform.empty()) {
    p.platform = o.platform;
    if (root.Has("platform")) root.Raw("platform");
  } else if (root.Has("platform")) {
    p.platform = io::ResolveRelative(root.String("platform"), file);
  }
  const config::TaskConfig cfg = config::LoadTaskConfig(p.config.empty() ? config::DefaultTaskFile() : p.config);

  p.conditions = root.Strings("conditions");
  if (p.conditions.empty()) root.Fail("conditions", "empty list");
  std::set<std::string> seen;
  for (const auto& n : p.conditions) {
    if (!seen.insert(n).second) root.Fail("conditions", "condition '" + n + "' listed twice");
    try {
      (void)config::ResolveCondition(cfg, n);
    } catch (const InputError&) {
      std::vector<std::string> known;
      for (const auto& c : cfg.conditions) known.push_back(c.name);
      root.Fail("conditions", "unknown condition '" + n + "' (configured in " + cfg.file + ": " + io::Join(known) +
                                  "; or a pair k<K>-w<omega>)");
    }
  }
  // The platform (and each condition's motion setup) must load before a run.
  (void)host::ResolveRun(p.config, p.conditions.front(), p.platform);

  if (root.Has("order")) {
    p.order = root.Strings("order");
    std::set<std::string> in_order;
    for (const auto& n : p.order) {
      if (!seen.count(n))
        root.Fail("order", "'" + n + "' is not in conditions [" + io::Join(p.conditions) +
                               "]; order must be a permutation of conditions");
      if (!in_order.insert(n).second)
        root.Fail("order", "'" + n + "' listed twice; order must be a permutation of conditions [" +
                               io::Join(p.conditions) + "]");
    }
    if (p.order.size() != p.conditions.size()) {
      std::vector<std::string> missing;
      for (const auto& n : p.conditions)
        if (!in_order.count(n)) missing.push_back(n);
      root.Fail("order", "missing " + io::Join(missing) + "; order must be a permutation of conditions [" +
                             io::Join(p.conditions) + "]");
    }
  }
  if (root.Has("subject_index"))
    p.subject_index = static_cast<int>(root.Integer("subject_index", {}, io::Range::Closed(0, 1e6)));

  io::YamlMap tr = root.Map("training");
  schema.Read(tr, "training.", p);
  if (p.training.min_runs > p.training.max_runs)
    tr.Fail("min_runs", "min_runs " + std::to_string(p.training.min_runs) + " is above max_runs " +
                            std::to_string(p.training.max_runs));
  io::YamlMap as = tr.Map("asymptote");
  schema.Read(as, "training.asymptote.", p);
  // (With min_runs == max_runs the rule never decides anything.)
  if (p.training.last > p.training.max_runs && p.training.min_runs < p.training.max_runs)
    as.Fail("last", "last " + std::to_string(p.training.last) + " is above training.max_runs " +
                        std::to_string(p.training.max_runs) + ", so the rule could never apply");
  as.Finish();
  tr.Finish();

  schema.Read(root, "", p);  // measurement_runs, run_length_s, break_s, countdown_s, score_s, seed, blind
  const double dt = cfg.task.dt;
  const double ticks = p.run_length_s / dt;
  if (std::fabs(ticks - std::round(ticks)) > 1e-6)
    root.Fail("run_length_s", io::FormatNumber(p.run_length_s, io::General(6)) +
                                  " s is not a whole number of ticks of " + io::FormatNumber(dt, io::General(6)) +
                                  " s (" + cfg.file + ")");
  if (p.run_length_s + 1e-9 < cfg.task.window)
    root.Fail("run_length_s", io::FormatNumber(p.run_length_s, io::General(6)) +
                                  " s is shorter than the measurement window (" +
                                  io::FormatNumber(cfg.task.window, io::General(6)) + " s, measurement_window_s in " +
                                  cfg.file + "), which the identification needs");
  {
    AnalysisWindow w;
    w.run_length_s = p.run_length_s;
    w.dt = dt;
    w.duration_s = cfg.task.duration;
    w.window_s = cfg.task.window;
    w.omega = cfg.task.target.omega;
    w.omega.insert(w.omega.end(), cfg.task.disturbance.omega.begin(), cfg.task.disturbance.omega.end());
    w.min_window_samples = ident::Options{}.min_window_samples;
    w.config_file = cfg.file;
    // Every run must be identifiable: found now, not after the subject flew.
    if (const std::string why = WhyNotAnalysable(w); !why.empty()) root.Fail("run_length_s", why);
  }
  if (root.Has("stick_profile")) {
    p.stick_profile = io::ResolveRelative(root.String("stick_profile"), file);
    if (!std::filesystem::is_regular_file(p.stick_profile))
      root.Fail("stick_profile", "no such file " + p.stick_profile);
    // The cockpit reads it; a bad value is found now, before the subject sits down.
    (void)stick::LoadStickProfile(p.stick_profile);
  } else if (!o.pilot) {
    root.Fail("stick_profile",
              "missing: the cockpit's stick profile is required with a human subject (not needed "
              "with --pilot)");
  }
  root.Finish();
  return p;
}

}  // namespace cybercue::session
