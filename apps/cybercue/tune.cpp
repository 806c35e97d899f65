// cybercue tune: the washout for a platform and a task (cueing/tune.h,
// docs/cueing-design.md section 5).
//   cybercue tune --spec FILE --out DIR [--jobs N] [--no-plots]
// Writes DIR/washout.yaml (the best chain: simulate, host and omct read it),
// DIR/pareto.csv, DIR/tune.json, DIR/report.md, DIR/figures/*.png
// (scripts/plot_tune.py) and DIR/experiment/{config,plan}.yaml to fly it with
// `cybercue experiment` and a simulated subject (an Eq. (1) result as that
// condition, any other chain through the plan's `washouts` key). Everything is computed before anything is written; bad
// input is one line, exit 1.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "command.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/cueing/tune.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/json.h"
#include "cybercue/io/number.h"
#include "cybercue/io/text.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::app {
namespace {

namespace fs = std::filesystem;

struct TuneOptions {
  std::string spec, out;
  int jobs = 0;
  bool no_plots = false;
};

std::string JNum(double v) { return std::isfinite(v) ? io::FormatNumber(v) : "null"; }
std::string F(double v, int prec = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}
using io::JsonString;
std::string Abs(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

std::string JsonEval(const cueing::TuneSpec& spec, const cueing::Evaluation& e, bool records) {
  std::ostringstream j;
  j << "{\"budget\": " << JNum(e.budget) << ", \"feasible\": " << (e.feasible ? "true" : "false")
    << ", \"stroke_used\": " << JNum(e.stroke) << ", \"speed_used\": " << JNum(e.speed)
    << ", \"fidelity\": " << JNum(e.cost) << ", \"limited_ticks\": " << e.limited_ticks
    << ", \"washout_limited_ticks\": " << e.washout_limited_ticks << ", \"parameters\": {";
  for (size_t i = 0; i < e.x.size(); ++i)
    j << (i ? ", " : "") << JsonString(spec.parameters[i].path) << ": " << JNum(e.x[i]);
  j << "}, \"points\": [";
  for (size_t i = 0; i < e.points.size(); ++i) {
    const auto& p = e.points[i];
    j << (i ? ", " : "") << "{\"channel\": " << JsonString(p.label) << ", \"gain\": " << JNum(p.gain)
      << ", \"phase_deg\": " << JNum(p.phase_deg) << ", \"distance\": " << JNum(p.distance)
      << ", \"region\": " << JsonString(p.region) << "}";
  }
  j << "]";
  if (records) {
    j << ", \"records\": [";
    for (size_t i = 0; i < e.records.size(); ++i) {
      const auto& r = e.records[i];
      j << (i ? ", " : "") << "\n      {\"name\": " << JsonString(r.name) << ", \"ticks\": " << r.ticks
        << ", \"stroke_used\": " << JNum(r.stroke) << ", \"speed_used\": " << JNum(r.speed)
        << ", \"limited_ticks\": " << r.limited_ticks << ", \"washout_limited_ticks\": " << r.washout_limited_ticks
        << "}";
    }
    j << "]";
  }
  j << "}";
  return j.str();
}

std::string G4(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// Parameters for humans: 4 significant digits, "(at min)"/"(at max)" where a
// bound holds the optimum (then a wider bound may do better).
std::string Params(const cueing::TuneSpec& spec, const cueing::Evaluation& e) {
  std::string s;
  for (size_t i = 0; i < e.x.size(); ++i) {
    const auto& p = spec.parameters[i];
    const double tol = 1e-6 * (p.hi - p.lo);
    s += (i ? ", " : "") + p.path + " = " + G4(e.x[i]) +
         (e.x[i] <= p.lo + tol   ? " (at min)"
          : e.x[i] >= p.hi - tol ? " (at max)"
                                 : "");
  }
  return s;
}

std::string PerceivedFrequencies(const cueing::TuneSpec& spec) {
  std::string s;
  for (size_t i = 0; i < spec.objective.frequencies.size(); ++i)
    s += (i ? ", " : "") + io::FormatNumber(spec.objective.frequencies[i]);
  return s;
}

// Per point: gain / phase of the channel's own output, and for the perceived
// objective d_cw, the perceived error in thresholds.
std::string PointsText(const cueing::Evaluation& e, bool perceived = false) {
  std::string s;
  for (size_t i = 0; i < e.points.size(); ++i) {
    const auto& p = e.points[i];
    s += (i ? "; " : "") + p.label + " " + F(p.gain, 3) + " / " + F(p.phase_deg, 1) + " deg" +
         (p.region.empty() ? "" : " (" + p.region + ")") +
         (perceived ? ", perceived error " + F(p.distance, 3) + " thresholds" : "");
  }
  return s;
}

// A finished tune, as every output file reads it.
struct TuneOutcome {
  TuneOutcome(const cueing::TuneSpec& s, size_t n, const cueing::TuneResult& r) : spec(s), records(n), res(r) {}
  const cueing::TuneSpec& spec;
  size_t records = 0;  // motion records
  const cueing::TuneResult& res;
  bool is_eq1 = false;                     // the best chain is an Eq. (1) condition:
  washout::Condition eq1;                  // this one
  fs::path dir;                            // --out
  std::string flight_condition;            // where the plan and simulate fly it
  std::string exp_cmd, sim_cmd, omct_cmd;  // the commands that fly it
  bool perceived() const { return spec.objective.type == cueing::ObjectiveType::kPerceived; }
};

// Task and plan files for the behavioural check: a plan with one condition
// flown by the task file's pilot. An Eq. (1) result is that condition
// itself; any other chain is flown in the spec's closed-loop condition
// (else one-to-one) through the plan's `washouts` key.
std::pair<std::string, std::string> ExperimentFiles(const TuneOutcome& t) {
  const auto& spec = t.spec;
  const bool is_eq1 = t.is_eq1;
  const fs::path& dir = t.dir;
  const std::string exp_file =
      spec.closed_loop.empty() ? config::DefaultTaskFile() : spec.closed_loop.front().experiment_file;
  const auto cfg = config::LoadTaskConfig(exp_file);
  const washout::Condition cond = is_eq1 ? t.eq1 : config::ResolveCondition(cfg, t.flight_condition);
  YAML::Node n = YAML::LoadFile(exp_file);
  n["platform"] = Abs(spec.platform_file);
  n["criterion"] = Abs(cfg.criterion_file);
  for (const auto& [k, v] : cfg.pilot_files) n["pilots"][k] = Abs(v);
  YAML::Emitter em;
  em << n;
  std::string exp_cfg_text = "# Written by cybercue tune: " + Abs(exp_file) +
                             " with the tune's platform and absolute paths.\n" + std::string(em.c_str()) + "\n";
  const std::string pfile = config::DefaultPilotFile(cfg, cond);
  const auto pp = config::LoadPilotFile(pfile);
  std::ostringstream pl;
  if (is_eq1)
    pl << "# Written by cybercue tune: the tuned washout, Eq. (1) " << cond.name << ", flown by the simulated\n";
  else
    pl << "# Written by cybercue tune: the tuned chain (washout.yaml) flown in condition " << cond.name
       << " in place of\n# its Eq. (1) chain, by the simulated\n";
  pl << "# pilot " << Abs(pfile) << " (the experiment config's pilot for a motion condition).\n"
     << "conditions: [" << cond.name << "]\n";
  if (!is_eq1) pl << "washouts: {" << cond.name << ": " << Abs((dir / "washout.yaml").string()) << "}\n";
  pl << "repetitions: " << spec.check_repetitions << "\nseed: 1\nsubjects:\n  S1:\n    " << cond.name
     << ": {K_v: " << io::FormatNumber(pp.K_v) << ", T_L: " << io::FormatNumber(pp.T_L)
     << ", tau_v: " << io::FormatNumber(pp.tau_v) << ", K_m: " << io::FormatNumber(pp.K_m)
     << ", tau_m: " << io::FormatNumber(pp.tau_m) << ", omega_nm: " << io::FormatNumber(pp.omega_nm)
     << ", zeta_nm: " << io::FormatNumber(pp.zeta_nm) << ", remnant: {K_n: " << io::FormatNumber(pp.remnant.K_n)
     << ", T_n: " << io::FormatNumber(pp.remnant.T_n) << "}}\n";
  return {exp_cfg_text, pl.str()};
}

// washout.yaml: the best chain, its provenance and figures in the comment.
std::string WashoutYaml(const TuneOutcome& t, const washout::ChainSpec& best_chain) {
  const auto& spec = t.spec;
  const auto& res = t.res;
  std::ostringstream comment;
  comment << "Written by cybercue tune from " << spec.file << "\n"
          << "base chain " << spec.chain_file << ", platform " << spec.platform_file << "\n"
          << "tuned: " << Params(spec, res.best) << "\n"
          << "stroke used " << F(res.best.stroke, 4) << " (limit " << F(res.stroke_limit, 3) << "), leg speed used "
          << F(res.best.speed, 4) << " (knee " << F(res.knee, 3) << "), limiter idle on " << t.records
          << " records\nfidelity cost " << io::FormatNumber(res.best.cost) << ": "
          << PointsText(res.best, t.perceived());
  return cueing::ChainToYaml(best_chain, comment.str());
}

// pareto.csv: every budget of the sweep.
std::string ParetoCsv(const TuneOutcome& t) {
  const auto& spec = t.spec;
  const auto& res = t.res;
  std::ostringstream csv;
  csv << "budget,stroke_used,speed_used,fidelity,feasible,on_front";
  for (const auto& p : spec.parameters) csv << ',' << p.path;
  std::vector<std::string> labels;
  for (const auto& e : res.sweep)
    if (e.feasible) {
      for (const auto& p : e.points) labels.push_back(p.label);
      break;
    }
  // The perceived objective adds each point's perceived error in thresholds.
  const bool perceived_csv = t.perceived();
  for (const auto& l : labels) {
    csv << ',' << l << "_gain," << l << "_phase_deg," << l << "_region";
    if (perceived_csv) csv << ',' << l << "_perceived_thresholds";
  }
  csv << '\n';
  for (size_t i = 0; i < res.sweep.size(); ++i) {
    const auto& e = res.sweep[i];
    const bool front = std::find(res.front.begin(), res.front.end(), i) != res.front.end();
    csv << io::FormatNumber(e.budget) << ',' << io::FormatNumber(e.stroke) << ',' << io::FormatNumber(e.speed) << ','
        << io::FormatNumber(e.cost) << ',' << (e.feasible ? 1 : 0) << ',' << (front ? 1 : 0);
    for (size_t k = 0; k < spec.parameters.size(); ++k)
      csv << ',' << (k < e.x.size() ? io::FormatNumber(e.x[k]) : "nan");
    for (size_t k = 0; k < labels.size(); ++k) {
      if (k < e.points.size()) {
        csv << ',' << io::FormatNumber(e.points[k].gain) << ',' << io::FormatNumber(e.points[k].phase_deg) << ','
            << e.points[k].region;
        if (perceived_csv) csv << ',' << io::FormatNumber(e.points[k].distance);
      } else {
        csv << ",nan,nan,";
        if (perceived_csv) csv << ",nan";
      }
    }
    csv << '\n';
  }
  return csv.str();
}

// tune.json: the spec's names, the search's figures, start, best, sweep, front.
std::string TuneJson(const TuneOutcome& t) {
  const auto& spec = t.spec;
  const auto& res = t.res;
  std::ostringstream js;
  js << "{\n  \"spec\": " << JsonString(spec.file) << ",\n  \"platform\": " << JsonString(spec.platform_file)
     << ",\n  \"chain\": " << JsonString(spec.chain_file) << ",\n  \"objective\": \""
     << (spec.objective.type == cueing::ObjectiveType::kSchroeder ? "schroeder"
         : spec.objective.type == cueing::ObjectiveType::kOmct    ? "omct"
                                                                  : "perceived")
     << "\","
     << (t.perceived() ? "\n  \"perception\": " + JsonString(spec.objective.perception_file) + "," : std::string())
     << "\n  \"stroke_margin\": " << JNum(spec.stroke_margin) << ",\n  \"stroke_limit\": " << JNum(res.stroke_limit)
     << ",\n  \"knee\": " << JNum(res.knee) << ",\n  \"records\": " << t.records
     << ",\n  \"evaluations\": " << res.evaluations << ",\n  \"threads\": " << res.threads
     << ",\n  \"seconds\": " << JNum(res.seconds) << ",\n  \"parameters\": [";
  for (size_t i = 0; i < spec.parameters.size(); ++i)
    js << (i ? ", " : "") << "{\"path\": " << JsonString(spec.parameters[i].path)
       << ", \"min\": " << JNum(spec.parameters[i].lo) << ", \"max\": " << JNum(spec.parameters[i].hi)
       << ", \"log\": " << (spec.parameters[i].log ? "true" : "false") << "}";
  js << "],\n  \"criterion\": " << JsonString(spec.objective.criterion_file)
     << ",\n  \"start\": " << JsonEval(spec, res.start, true) << ",\n  \"best\": " << JsonEval(spec, res.best, true)
     << ",\n  \"eq1_condition\": " << (t.is_eq1 ? JsonString(t.eq1.name) : "null") << ",\n  \"sweep\": [";
  for (size_t i = 0; i < res.sweep.size(); ++i) js << (i ? ",\n    " : "\n    ") << JsonEval(spec, res.sweep[i], false);
  js << "\n  ],\n  \"front\": [";
  for (size_t i = 0; i < res.front.size(); ++i) js << (i ? ", " : "") << res.front[i];
  js << "]\n}\n";
  return js.str();
}

// report.md's head: the spec, the platform, the chain, the objective, the
// constraints and the search.
void ReportHead(std::ostringstream& md, const TuneOutcome& t) {
  const auto& spec = t.spec;
  const auto& res = t.res;
  md << "# Washout tuning: " << fs::path(spec.file).filename().string() << "\n\n"
     << "- Spec: `" << spec.file << "`\n- Platform: `" << spec.platform_file << "` (legs "
     << F(spec.platform.geometry.leg_min, 3) << "-" << F(spec.platform.geometry.leg_max, 3) << " m, limiter knee "
     << F(res.knee, 2) << ")\n- Chain: `" << spec.chain_file << "`\n- Objective: "
     << (spec.objective.type == cueing::ObjectiveType::kSchroeder
             ? "Schroeder, sum over channels of ((1 - gain)/" + io::FormatNumber(spec.objective.gain_scale) +
                   ")^2 + (phase/" + io::FormatNumber(spec.objective.phase_scale_deg) + " deg)^2 at " +
                   io::FormatNumber(spec.objective.frequency) + " rad/s"
         : spec.objective.type == cueing::ObjectiveType::kOmct
             ? "OMCT target `" + spec.objective.target_file + "`"
             : "perceived error, mean over channels and frequencies (" + PerceivedFrequencies(spec) +
                   " rad/s) of the sum over the six simulator outputs of (perceived error / threshold)^2, "
                   "perception `" +
                   spec.objective.perception_file + "`")
     << (spec.objective.actuator ? ", actuator model included" : "") << " (0 = perfect)\n"
     << "- Constraints on every record: limiter idle (stroke and leg speed <= knee " << F(res.knee, 2)
     << "), stroke <= 1 - margin " << F(spec.stroke_margin, 2) << "; together stroke <= " << F(res.stroke_limit, 3)
     << "\n- Search: NLopt GN_DIRECT_L " << spec.search.global_evals << " + LN_COBYLA " << spec.search.local_evals
     << " evaluations per budget, " << res.sweep.size() << " budgets, " << res.evaluations << " evaluations, "
     << res.threads << " threads, " << F(res.seconds, 1) << " s\n\n";
}

// report.md: one page.
std::string ReportMd(const TuneOutcome& t) {
  const auto& spec = t.spec;
  const auto& res = t.res;
  std::ostringstream md;
  ReportHead(md, t);
  md << "## Best parameters\n\n| parameter | min | max | start | best | note |\n|---|---|---|---|---|---|\n";
  for (size_t i = 0; i < spec.parameters.size(); ++i) {
    const auto& p = spec.parameters[i];
    const double x = res.best.x[i], tol = 1e-6 * (p.hi - p.lo);
    md << "| " << p.path << " | " << io::FormatNumber(p.lo) << " | " << io::FormatNumber(p.hi) << " | "
       << io::FormatNumber(res.start.x[i]) << " | **" << io::FormatNumber(x) << "** | "
       << (x <= p.lo + tol   ? "at its lower bound: a wider bound may do better"
           : x >= p.hi - tol ? "at its upper bound: a wider bound may do better"
                             : "")
       << " |\n";
  }
  const bool perceived = t.perceived();
  const char* points_name = perceived ? "Perceived points" : "Schroeder point";
  md << "\nFidelity cost " << F(res.best.cost, 4) << " (start " << F(res.start.cost, 4) << "). " << points_name << ": "
     << PointsText(res.best, perceived) << " (start: " << PointsText(res.start, perceived) << ").\n\n";
  md << "## Constraint margins per record (best washout)\n\n"
     << "| record | ticks | stroke used | stroke margin | leg speed used | limiter ticks | washout-limit ticks |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& r : res.best.records)
    md << "| " << r.name << " | " << r.ticks << " | " << F(r.stroke, 4) << " | " << F(1.0 - r.stroke, 4) << " | "
       << F(r.speed, 4) << " | " << r.limited_ticks << " | " << r.washout_limited_ticks << " |\n";
  md << "\nThe start chain uses stroke " << F(res.start.stroke, 4) << ", leg speed " << F(res.start.speed, 4)
     << (res.start.feasible ? " (within the limits)" : " (outside the limits)") << ".\n\n";
  md << "## Pareto front: fidelity against stroke used\n\n| budget | stroke used | fidelity cost | parameters | "
     << points_name << " |\n|---|---|---|---|---|\n";
  for (size_t i : res.front) {
    const auto& e = res.sweep[i];
    md << "| " << F(e.budget, 3) << " | " << F(e.stroke, 4) << " | " << F(e.cost, 4) << " | " << Params(spec, e)
       << " | " << PointsText(e, perceived) << " |\n";
  }
  int infeasible = 0;
  for (const auto& e : res.sweep) infeasible += !e.feasible;
  md << "\n"
     << res.front.size() << " non-dominated of " << res.sweep.size() << " budgets"
     << (infeasible ? " (" + std::to_string(infeasible) + " with no feasible point)" : std::string()) << "; "
     << "pareto.csv has every budget, figures/ the plots.\n\n## Fly it\n\n";
  if (t.is_eq1)
    md << "The tuned washout is the seed's Eq. (1) condition `" << t.eq1.name << "`; it can be flown at once by a "
       << "simulated subject with\n\n    " << t.exp_cmd << "\n\n";
  else
    md << "The tuned chain is not an Eq. (1) condition; the plan flies it in condition `" << t.flight_condition
       << "` through its `washouts` key (in place of that condition's Eq. (1) chain), so it can be flown at once "
       << "by a simulated subject with\n\n    " << t.exp_cmd << "\n\nor run by run:\n\n";
  md << "    " << t.sim_cmd << "\n    " << t.omct_cmd << "\n";
  return md.str();
}

// scripts/plot_tune.py on the output folder (a failure is a warning: the
// CSV, JSON and report are complete without the figures).
void RunPlots(const TuneOptions& o) {
  const char* py = std::getenv("CYBERCUE_PYTHON");
  const std::string python = py && *py ? py : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
  const std::string script = (fs::path(CYBERCUE_SOURCE_CONFIG_DIR).parent_path() / "scripts" / "plot_tune.py").string();
  const std::string cmd = io::ShellQuote(python) + " " + io::ShellQuote(script) + " " + io::ShellQuote(o.out);
  std::fflush(stdout);
  if (std::system(cmd.c_str()) != 0)
    std::fprintf(stderr, "tune: warning: plotting failed (%s); the CSV, JSON and report are complete\n", cmd.c_str());
}

int RunTuneCommand(const TuneOptions& o) {
  const auto spec = cueing::LoadTuneSpec(o.spec);
  const auto records = cueing::BuildMotionSet(spec, o.jobs);
  const auto res = cueing::RunTune(spec, records, o.jobs);
  const auto best_chain = cueing::ApplyParameters(spec.chain, spec.parameters, res.best.x);
  TuneOutcome t(spec, records.size(), res);
  t.is_eq1 = cueing::AsEq1Condition(best_chain, &t.eq1);
  const fs::path dir(o.out);
  t.dir = dir;
  t.flight_condition =
      t.is_eq1 ? t.eq1.name : (spec.closed_loop.empty() ? "one-to-one" : spec.closed_loop.front().condition);
  t.exp_cmd = "cybercue experiment --plan " + (dir / "experiment" / "plan.yaml").string() + " --config " +
              (dir / "experiment" / "config.yaml").string() + " --out " + (dir / "experiment" / "out").string();
  t.sim_cmd = "cybercue simulate --condition " + t.flight_condition + " --platform " + spec.platform_file +
              " --washout " + (dir / "washout.yaml").string() + " --out run.csv";
  t.omct_cmd = "cybercue omct --platform " + spec.platform_file + " --washout " + (dir / "washout.yaml").string() +
               " --out " + (dir / "omct").string();

  // Everything is computed before anything is written.
  const auto [exp_cfg_text, plan_text] = ExperimentFiles(t);
  const std::string washout_yaml = WashoutYaml(t, best_chain);
  const std::string csv = ParetoCsv(t), js = TuneJson(t), md = ReportMd(t);

  fs::create_directories(dir / "figures");
  io::WriteTextFile((dir / "washout.yaml").string(), washout_yaml);
  io::WriteTextFile((dir / "pareto.csv").string(), csv);
  io::WriteTextFile((dir / "tune.json").string(), js);
  io::WriteTextFile((dir / "report.md").string(), md);
  fs::create_directories(dir / "experiment");
  io::WriteTextFile((dir / "experiment" / "config.yaml").string(), exp_cfg_text);
  io::WriteTextFile((dir / "experiment" / "plan.yaml").string(), plan_text);
  std::printf("tune: %zu records, %lld evaluations on %d threads in %.1f s\n", records.size(),
              static_cast<long long>(res.evaluations), res.threads, res.seconds);
  std::printf("tune: best %s: fidelity cost %.4f, stroke used %.4f (limit %.3f), %s\n", Params(spec, res.best).c_str(),
              res.best.cost, res.best.stroke, res.stroke_limit, PointsText(res.best, t.perceived()).c_str());
  std::printf("tune: Pareto front %zu points; wrote %s/{washout.yaml,pareto.csv,tune.json,report.md}\n",
              res.front.size(), o.out.c_str());
  std::printf("tune: fly it: %s\n", t.exp_cmd.c_str());
  if (!o.no_plots) RunPlots(o);
  return 0;
}

Registrar tune_command{
    "tune",
    "Tune a washout chain for a platform and a motion set: best Schroeder/OMCT fidelity with the limiter "
    "idle and a stroke margin; Pareto front, report",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<TuneOptions>();
      sub.add_option("--spec", o->spec, "Tune spec (config/tune/*.yaml)")->required();
      sub.add_option("--out", o->out, "Output directory")->required();
      sub.add_option("--jobs", o->jobs, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
      sub.add_flag("--no-plots", o->no_plots, "Do not run scripts/plot_tune.py");
      return [o] { return RunTuneCommand(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
