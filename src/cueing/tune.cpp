// Washout tuning (cueing/tune.h). Offline code: allocation is fine here.
#include "cybercue/cueing/tune.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>

#include <nlopt.hpp>

#include "cybercue/cueing/cue.h"
#include "cybercue/cueing/euler.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/io/schema.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/signal/difference.h"
#include "cybercue/task/run_loop.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

namespace fs = std::filesystem;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

int Threads(int threads) {
  if (threads > 0) return threads;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? static_cast<int>(n) : 1;
}

// Runs f(i) for i in [0, n) on `threads` workers; results go to slots owned
// by i, so the outcome does not depend on the schedule. The first exception
// is rethrown after every worker has stopped.
template <class F>
void ParallelFor(size_t n, int threads, F f) {
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex m;
  auto work = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        f(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  const int t = std::max(1, std::min<int>(threads, static_cast<int>(n)));
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

// --- parameter paths --------------------------------------------------------

const char* const kShapingNames[6] = {"fx", "fy", "fz", "p", "q", "r"};

struct ParamRef {
  enum Kind { kBlock, kScale, kLimit } kind = kBlock;
  size_t channel = 0, block = 0;
  std::string field;
  int input = 0;
  bool positive = false;  // the field must stay > 0
};

// Empty on success, else the problem.
std::string Resolve(const washout::ChainSpec& c, const std::string& path, ParamRef* r) {
  for (int kind = 0; kind < 2; ++kind) {
    const std::string pre = kind == 0 ? "scale." : "limit.";
    if (path.rfind(pre, 0) == 0) {
      const std::string in = path.substr(pre.size());
      for (int i = 0; i < 6; ++i)
        if (in == kShapingNames[i]) {
          r->kind = kind == 0 ? ParamRef::kScale : ParamRef::kLimit;
          r->input = i;
          r->positive = kind == 1;
          return "";
        }
      return "'" + in + "' is not an input of " + pre + " (fx fy fz p q r)";
    }
  }
  const auto b = path.find(".blocks[");
  if (b == std::string::npos) return "expected <channel>.blocks[<i>].<field>, scale.<input> or limit.<input>";
  const std::string name = path.substr(0, b);
  const auto close = path.find("].", b);
  if (close == std::string::npos) return "expected <channel>.blocks[<i>].<field>";
  const std::string idx = path.substr(b + 8, close - b - 8);
  char* end = nullptr;
  const long i = std::strtol(idx.c_str(), &end, 10);
  if (idx.empty() || *end != '\0' || i < 0) return "block index '" + idx + "' is not a non-negative integer";
  r->field = path.substr(close + 2);
  int found = 0;
  for (size_t k = 0; k < c.channels.size(); ++k)
    if (c.channels[k].name == name) {
      r->channel = k;
      ++found;
    }
  if (found == 0) return "the chain " + c.source + " has no channel named '" + name + "'";
  if (found > 1) return "the chain " + c.source + " has " + std::to_string(found) + " channels named '" + name + "'";
  const auto& ch = c.channels[r->channel];
  if (static_cast<size_t>(i) >= ch.blocks.size())
    return "channel '" + name + "' has " + std::to_string(ch.blocks.size()) + " blocks (index " + idx + ")";
  r->block = static_cast<size_t>(i);
  r->kind = ParamRef::kBlock;
  const auto& bs = ch.blocks[r->block];
  using T = washout::BlockSpec::Type;
  std::vector<std::string> ok;
  switch (bs.type) {
    case T::kGain:
      ok = {"k"};
      break;
    case T::kHighPass:
      ok = {"k", "omega"};
      if (bs.order >= 2) ok.push_back("zeta");
      if (bs.order == 3) ok.push_back("omega_b");
      break;
    case T::kLowPass:
      ok = {"k", "omega"};
      if (bs.order == 2) ok.push_back("zeta");
      break;
    case T::kIntegrator:
      break;
    case T::kRateLimit:
      ok = {"rate"};
      break;
    case T::kMagnitudeLimit:
      ok = {"limit"};
      break;
  }
  if (std::find(ok.begin(), ok.end(), r->field) == ok.end()) {
    std::string list;
    for (const auto& f : ok) list += (list.empty() ? "" : " ") + f;
    return "block " + idx + " of channel '" + name + "' has no tunable field '" + r->field +
           "' (it has: " + (list.empty() ? "none" : list) + ")";
  }
  r->positive = r->field != "k";
  return "";
}

double* Ref(washout::ChainSpec* c, const ParamRef& r) {
  if (r.kind == ParamRef::kScale) return &c->shaping.scale[static_cast<size_t>(r.input)];
  if (r.kind == ParamRef::kLimit) return &c->shaping.limit[static_cast<size_t>(r.input)];
  auto& b = c->channels[r.channel].blocks[r.block];
  if (r.field == "k") return &b.k;
  if (r.field == "omega") return &b.omega;
  if (r.field == "zeta") return &b.zeta;
  if (r.field == "omega_b") return &b.omega_b;
  if (r.field == "rate") return &b.rate;
  return &b.limit;
}

// --- motion records ---------------------------------------------------------

void CheckTime(const std::vector<double>& t, double dt, const std::string& file) {
  if (t.size() < 3) throw InputError(file + ": fewer than 3 rows");
  for (size_t k = 0; k < t.size(); ++k)
    if (std::abs(t[k] - static_cast<double>(k) * dt) > 1e-6 + 1e-9 * std::abs(t[k]))
      throw InputError(file + ": column 't' must start at 0 with step " + io::FormatNumber(dt) + " s (row " +
                       std::to_string(k + 1) + " has t = " + io::FormatNumber(t[k]) + ")");
}

// --- objective --------------------------------------------------------------

double WrapDeg(double d) {
  d = std::fmod(d + 180.0, 360.0);
  if (d < 0) d += 360.0;
  return d - 180.0;
}

struct CriterionCache {
  std::mutex m;
  std::string file;
  fidelity::SchroederCriterion c;
};
CriterionCache& Cache() {
  static CriterionCache cache;
  return cache;
}

std::string RegionOf(const std::string& file, double freq, double gain, double phase_deg) {
  if (file.empty()) return "";
  auto& cache = Cache();
  std::lock_guard<std::mutex> lock(cache.m);
  if (cache.file != file) {
    cache.c = config::LoadSchroederCriterion(file);
    cache.file = file;
  }
  if (std::abs(cache.c.frequency - freq) > 1e-12) return "";
  for (const auto& r : cache.c.regions)
    if (fidelity::InsidePolygon(r.polygon, gain, std::abs(phase_deg))) return r.name;
  return cache.c.fallback;
}

}  // namespace

// --- spec -------------------------------------------------------------------

void LoadOmctTarget(const std::string& file, TuneObjective* o) {
  auto root = io::YamlMap::LoadFile(file);
  o->gain_scale_db = root.Number("gain_scale_db", 3.0, io::Range::Positive());
  o->phase_scale_deg = root.Number("phase_scale_deg", 30.0, io::Range::Positive());
  o->target.clear();
  for (auto& p : root.MapList("points")) {
    OmctTargetPoint t;
    const std::string in = p.String("input"), out = p.String("output");
    p.Check(ParseChannel(in, &t.input), "input", "unknown channel '" + in + "' (fx fy fz p q r)");
    p.Check(ParseSimOutput(out, &t.output), "output",
            "unknown output '" + out + "' (f_x_sim f_y_sim f_z_sim p_sim q_sim r_sim)");
    t.omega = p.Number("omega", {}, io::Range::Positive());
    t.gain = p.Number("gain", {}, io::Range::Positive());
    t.phase_deg = p.Number("phase_deg", {}, io::Range::Closed(-360, 360));
    p.Finish();
    o->target.push_back(t);
  }
  if (o->target.empty()) root.Fail("points", "no target points");
  root.Finish();
}

namespace {

// parameters: each a path into the chain with its bounds.
void LoadParameters(io::YamlMap& root, TuneSpec& s) {
  auto params = root.MapList("parameters");
  if (params.empty()) root.Fail("parameters", "no parameters to tune");
  for (auto& p : params) {
    TuneParameter t;
    t.path = p.String("path");
    ParamRef r;
    const std::string problem = Resolve(s.chain, t.path, &r);
    if (!problem.empty()) p.Fail("path", problem);
    for (const auto& q : s.parameters)
      if (q.path == t.path) p.Fail("path", "'" + t.path + "' is listed twice");
    t.lo = p.Number("min");
    t.hi = p.Number("max");
    t.log = p.Bool("log", false);
    if (!(t.lo < t.hi)) p.Fail("min", "min " + io::FormatNumber(t.lo) + " must be below max " + io::FormatNumber(t.hi));
    if (r.positive && t.lo <= 0) p.Fail("min", "'" + t.path + "' must stay > 0 (min " + io::FormatNumber(t.lo) + ")");
    if (t.log && t.lo <= 0) p.Fail("log", "a log-scaled parameter needs min > 0");
    p.Finish();
    s.parameters.push_back(t);
  }
}

// motion: the closed-loop sources, run files and aircraft files.
void LoadMotionSet(io::YamlMap& root, const std::string& file, TuneSpec& s) {
  auto m = root.Map("motion");
  if (m.Has("closed_loop")) {
    for (auto& c : m.MapList("closed_loop")) {
      ClosedLoopSource src;
      src.experiment_file =
          c.Has("experiment") ? io::ResolveRelative(c.String("experiment"), file) : config::DefaultTaskFile();
      if (!c.Has("experiment")) c.Raw("experiment");
      src.condition = c.String("condition");
      src.runs = static_cast<int>(c.Integer("runs", 1, io::Range::Closed(1, 100)));
      src.seed = static_cast<uint64_t>(c.Integer("seed", 1, io::Range::NonNegative()));
      const auto cfg = config::LoadTaskConfig(src.experiment_file);
      washout::Condition cond;
      try {
        cond = config::ResolveCondition(cfg, src.condition);
      } catch (const InputError& e) {
        c.Fail("condition", e.what());
      }
      if (std::abs(cfg.task.dt - s.dt) > 1e-12)
        c.Fail("experiment", "the task's sample period " + io::FormatNumber(cfg.task.dt) + " s is not the tune's " +
                                 io::FormatNumber(s.dt) + " s");
      src.pilot_file =
          c.Has("pilot") ? io::ResolveRelative(c.String("pilot"), file) : config::DefaultPilotFile(cfg, cond);
      if (!c.Has("pilot")) c.Raw("pilot");
      config::LoadPilotFile(src.pilot_file);  // errors now, not after the search
      c.Finish();
      s.closed_loop.push_back(src);
    }
  }
  auto files = [&](const std::string& key, std::vector<std::string>* out) {
    if (!m.Has(key)) {
      m.Raw(key);
      return;
    }
    for (const auto& f : m.Strings(key)) {
      const std::string r = io::ResolveRelative(f, file);
      if (!fs::is_regular_file(r)) m.Fail(key, "file not found: " + r);
      out->push_back(r);
    }
  };
  files("runs", &s.run_files);
  files("aircraft", &s.aircraft_files);
  m.Finish();
  if (s.closed_loop.empty() && s.run_files.empty() && s.aircraft_files.empty())
    root.Fail("motion", "the motion set is empty (give closed_loop, runs or aircraft)");
}

// objective: schroeder (default), perceived or omct, with their own keys.
// objective.channels: aircraft channels (default [p]), at least one.
void ReadChannels(io::YamlMap& o, std::vector<Channel>* out) {
  out->clear();
  const auto chans = o.Has("channels") ? o.Strings("channels") : std::vector<std::string>{"p"};
  if (!o.Has("channels")) o.Raw("channels");
  for (const auto& c : chans) {
    Channel ch;
    o.Check(ParseChannel(c, &ch), "channels", "unknown channel '" + c + "' (fx fy fz p q r)");
    out->push_back(ch);
  }
  if (out->empty()) o.Fail("channels", "no channels");
}

void LoadObjective(io::YamlMap& root, const std::string& file, TuneSpec& s) {
  // Optional: the default is Schroeder on p.
  io::YamlMap o = root.MapOrEmpty("objective");
  const std::string type = o.String("type", "schroeder");
  s.objective.actuator = o.Bool("actuator", false);
  if (type == "schroeder") {
    s.objective.type = ObjectiveType::kSchroeder;
    ReadChannels(o, &s.objective.channels);
    s.objective.frequency = o.Number("frequency_rad_s", 1.0, io::Range::Positive());
    s.objective.gain_scale = o.Number("gain_scale", 0.4, io::Range::Positive());
    s.objective.phase_scale_deg = o.Number("phase_scale_deg", 30.0, io::Range::Positive());
    s.objective.criterion_file = o.Has("criterion") ? io::ResolveRelative(o.String("criterion"), file)
                                                    : config::DefaultConfigDir() + "/criteria/schroeder-roll.yaml";
    if (!o.Has("criterion")) o.Raw("criterion");
    config::LoadSchroederCriterion(s.objective.criterion_file);
    o.Raw("target");
    if (o.Has("target")) o.Fail("target", "only for type omct");
    for (const char* k : {"frequencies_rad_s", "perception"}) {
      o.Raw(k);
      if (o.Has(k)) o.Fail(k, "only for type perceived");
    }
  } else if (type == "perceived") {
    s.objective.type = ObjectiveType::kPerceived;
    ReadChannels(o, &s.objective.channels);
    if (o.Has("frequencies_rad_s")) {
      s.objective.frequencies = o.Numbers("frequencies_rad_s", 0, io::Range::Positive());
      if (s.objective.frequencies.empty()) o.Fail("frequencies_rad_s", "no frequencies");
    } else {
      o.Raw("frequencies_rad_s");
    }
    s.objective.perception_file =
        o.Has("perception") ? io::ResolveRelative(o.String("perception"), file) : DefaultPerceptionFile();
    if (!o.Has("perception")) o.Raw("perception");
    o.Check(std::filesystem::is_regular_file(s.objective.perception_file), "perception",
            "no perception file " + s.objective.perception_file);
    s.objective.perception = LoadPerceptionFile(s.objective.perception_file);  // its errors name its own lines
    for (const char* k : {"frequency_rad_s", "gain_scale", "phase_scale_deg", "criterion", "target"}) {
      o.Raw(k);
      if (o.Has(k))
        o.Fail(k, std::string("not for type perceived") +
                      (std::string(k) == "frequency_rad_s" ? " (frequencies_rad_s: [..])" : ""));
    }
  } else if (type == "omct") {
    s.objective.type = ObjectiveType::kOmct;
    s.objective.target_file = io::ResolveRelative(o.String("target"), file);
    LoadOmctTarget(s.objective.target_file, &s.objective);
    for (const char* k : {"channels", "frequency_rad_s", "gain_scale", "phase_scale_deg", "criterion"}) {
      o.Raw(k);
      if (o.Has(k)) o.Fail(k, "only for type schroeder");
    }
    for (const char* k : {"frequencies_rad_s", "perception"}) {
      o.Raw(k);
      if (o.Has(k)) o.Fail(k, "only for type perceived");
    }
  } else {
    o.Fail("type", "unknown objective '" + type + "' (schroeder, omct, perceived)");
  }
  o.Finish();
}

}  // namespace

const io::Schema<TuneSpec>& TuneSpecSchema() {
  using S = TuneSpec;
  static const io::Schema<TuneSpec> x = [] {
    io::Schema<TuneSpec> d;
    auto declared = [&](const char* key, const char* type, const char* def, const char* range, const char* help) {
      d.Declared({key, type, "", def, range, help});
    };
    declared("platform", "path", "the shipped platform", "", "the platform the candidates must stay inside");
    declared("chain", "path", "required", "",
             "the washout chain whose parameters are tuned; the output keeps its format");
    declared("parameters[].path", "string", "required", "in the chain, each once",
             "`<channel>.blocks[<i>].<field>` (k, omega, zeta, omega_b, rate, limit, as the block has them) or "
             "`scale.<in>` / `limit.<in>` (in = fx fy fz p q r); quote it inside `{ }`");
    declared("parameters[].min", "number", "required", "< max; > 0 for a positive field", "lower bound");
    declared("parameters[].max", "number", "required", "> min", "upper bound");
    declared("parameters[].log", "bool", "false", "min > 0 when true", "search in log x (break frequencies)");
    declared("motion.closed_loop[].condition", "string", "required", "a condition of the task file",
             "the roll task closed by the simulated pilot, with this condition's Eq. (1) washout");
    declared("motion.closed_loop[].runs", "integer", "1", "[1, 100]", "runs; run r uses remnant seed seed + r");
    declared("motion.closed_loop[].seed", "integer", "1", ">= 0", "first remnant seed");
    declared("motion.closed_loop[].experiment", "path", "the shipped task file", "its dt is the tune's",
             "the task file");
    declared("motion.closed_loop[].pilot", "path", "the task file's pilot of the condition", "", "the pilot file");
    declared("motion.runs", "list of paths", "none", "existing files",
             "recorded run CSVs (phi; p, p_dot by central differences)");
    declared("motion.aircraft", "list of paths", "none", "existing files",
             "aircraft motion CSVs as `cue --motion` reads them (`t fx fy fz p q r`, optional `phi theta psi`; fz "
             "minus level 1 g unless the header declares `# specific_force: total`; an undeclared file whose fz "
             "averages within 30 % of 1 g over its first second is refused); with closed_loop and runs, at least one "
             "record in total");
    declared("objective.type", "`schroeder` \\| `perceived` \\| `omct`", "schroeder", "", "the cost (see *Objective*)");
    declared("objective.channels", "list of fx fy fz p q r", "[p]", ">= 1", "schroeder, perceived: aircraft channels");
    declared("objective.frequency_rad_s", "number, rad/s", "1", "> 0", "schroeder: the frequency of G_c and phi_c");
    declared("objective.gain_scale", "number", "0.4", "> 0", "schroeder: gain scale of d_c");
    declared("objective.phase_scale_deg", "number, deg", "30", "> 0", "schroeder: phase scale of d_c");
    declared("objective.criterion", "path", "the shipped schroeder-roll.yaml", "", "schroeder: the regions reported");
    declared("objective.target", "path", "required for omct", "", "omct: the target file");
    declared("objective.frequencies_rad_s", "list, rad/s", "[1]", "> 0, >= 1", "perceived: the frequencies");
    declared("objective.perception", "path", "telban-cardullo-2005.yaml", "", "perceived: the perception models");
    declared("objective.actuator", "bool", "false", "", "include the actuator model in the response");
    d.Number<double>(
        "constraints.stroke_margin", [](S& s) -> double& { return s.stroke_margin; }, "", 0.05,
        io::Range{0.0, 0.5, false, true}, "stroke kept free: the limit is min(1 - margin, limiter knee)");
    d.Integer<int>(
        "search.global_evals", [](S& s) -> int& { return s.search.global_evals; }, 150, io::Range::Closed(1, 1e6),
        "evaluations of the global search (GN_DIRECT_L)");
    d.Integer<int>(
        "search.local_evals", [](S& s) -> int& { return s.search.local_evals; }, 60, io::Range::Closed(0, 1e6),
        "evaluations of the local polish (LN_COBYLA)");
    d.Integer<int>(
        "search.pareto_points", [](S& s) -> int& { return s.search.pareto_points; }, 6, io::Range::Closed(1, 100),
        "stroke limits of the Pareto sweep; the last is the answer");
    d.Number<double>(
        "search.pareto_min_stroke", [](S& s) -> double& { return s.search.pareto_min_stroke; }, "", 0.2,
        io::Range{0.0, 1.0, true, true}, "the sweep's first stroke limit; below the stroke limit");
    d.Integer<int>(
        "check.repetitions", [](S& s) -> int& { return s.check_repetitions; }, 2, io::Range::Closed(1, 100),
        "runs per subject of the written experiment plan");
    return d;
  }();
  return x;
}

TuneSpec LoadTuneSpec(const std::string& file) {
  const io::Schema<TuneSpec>& schema = TuneSpecSchema();
  TuneSpec s;
  s.file = file;
  auto root = io::YamlMap::LoadFile(file);
  s.platform_file =
      root.Has("platform") ? io::ResolveRelative(root.String("platform"), file) : config::DefaultPlatformFile();
  if (!root.Has("platform")) root.Raw("platform");
  s.platform = config::LoadPlatformConfig(s.platform_file);
  s.chain_file = io::ResolveRelative(root.String("chain"), file);
  s.chain = config::LoadChainSpec(s.chain_file);
  // Every objective is the chain's linear frequency response and every
  // parameter a path into its channels: a planner has neither.
  if (!HasLinearResponse(s.chain))
    root.Fail("chain", "'" + s.chain_file +
                           "' is a planner chain (type: mpc), with no linear response or channel parameters to tune; "
                           "tune a classical chain (compare a planner with scripts/compare_cueing.py)");

  LoadParameters(root, s);
  LoadMotionSet(root, file, s);
  LoadObjective(root, file, s);
  io::YamlMap c = root.MapOrEmpty("constraints");
  schema.Read(c, "constraints.", s);
  c.Finish();
  io::YamlMap q = root.MapOrEmpty("search");
  schema.Read(q, "search.", s);
  q.Finish();
  io::YamlMap k = root.MapOrEmpty("check");
  schema.Read(k, "check.", s);
  k.Finish();
  root.Finish();
  const double smax = std::min(1.0 - s.stroke_margin, s.platform.limiter.knee);
  if (s.search.pareto_points > 1 && !(s.search.pareto_min_stroke < smax))
    throw InputError(file + ": key 'search.pareto_min_stroke': " + io::FormatNumber(s.search.pareto_min_stroke) +
                     " must be below the stroke limit " + io::FormatNumber(smax) +
                     " (min(1 - stroke_margin, limiter knee))");
  return s;
}

// --- records ----------------------------------------------------------------

MotionRecord ReadAircraftMotionCsv(const std::string& file, double dt) {
  // cue's reader: header comments, the declared convention, errors by line.
  const MotionSeries mo = ReadMotionCsv(file);
  // Undeclared is read as incremental: refuse one that is not.
  if (mo.declared != SpecificForce::kTotal)
    CheckIncrementalFz(mo, "declare it with the header comment '# specific_force: total'");
  const std::vector<double>& t = mo.t;
  CheckTime(t, dt, file);
  const size_t n = t.size();
  const std::vector<double>&fx = mo.fx, &fy = mo.fy, &p = mo.p, &q = mo.q, &r = mo.r;
  // Undeclared: minus level 1 g, the format above; total: 1 g added back.
  std::vector<double> fz = mo.fz;
  if (mo.declared == SpecificForce::kTotal)
    for (double& v : fz) v += kGravity;
  std::vector<double> phi(n), th(n), psi(n);
  if (!mo.phi.empty()) {
    phi = mo.phi;
    th = mo.theta;
    psi = mo.psi;
  } else {
    auto e = IntegrateEulerAngles(p, q, r, dt);  // rates only: attitude from the Euler kinematics
    phi = std::move(e.phi);
    th = std::move(e.theta);
    psi = std::move(e.psi);
  }
  const auto pd = signal::CentralDifference(p, dt), qd = signal::CentralDifference(q, dt),
             rd = signal::CentralDifference(r, dt);
  MotionRecord rec;
  rec.name = fs::path(file).filename().string();
  rec.motion.resize(n);
  for (size_t k = 0; k < n; ++k) {
    auto& m = rec.motion[k];
    m.fx = fx[k], m.fy = fy[k], m.fz = fz[k];
    m.p = p[k], m.q = q[k], m.r = r[k];
    m.p_dot = pd[k], m.q_dot = qd[k], m.r_dot = rd[k];
    m.phi = phi[k], m.theta = th[k], m.psi = psi[k];
  }
  return rec;
}

MotionRecord ReadRunMotion(const std::string& file, double dt) {
  const auto run = io::ReadRunCsv(file);
  CheckTime(run.t, dt, file);
  const auto p = signal::CentralDifference(run.phi, dt);
  const auto pd = signal::CentralDifference(p, dt);
  MotionRecord rec;
  rec.name = fs::path(file).filename().string();
  rec.motion.resize(run.size());
  for (size_t k = 0; k < run.size(); ++k) {
    rec.motion[k].phi = run.phi[k];
    rec.motion[k].p = p[k];
    rec.motion[k].p_dot = pd[k];
  }
  return rec;
}

std::vector<MotionRecord> BuildMotionSet(const TuneSpec& spec, int threads) {
  struct Job {
    size_t source;
    int run;
  };
  std::vector<Job> jobs;
  for (size_t i = 0; i < spec.closed_loop.size(); ++i)
    for (int r = 0; r < spec.closed_loop[i].runs; ++r) jobs.push_back({i, r});
  std::vector<MotionRecord> out(jobs.size());
  ParallelFor(jobs.size(), Threads(threads), [&](size_t j) {
    const auto& src = spec.closed_loop[jobs[j].source];
    const auto cfg = config::LoadTaskConfig(src.experiment_file);
    const auto cond = config::ResolveCondition(cfg, src.condition);
    const auto motion = config::LoadMotionSetup(cfg, spec.platform_file, "");
    const uint64_t seed = src.seed + static_cast<uint64_t>(jobs[j].run);
    pilot::SimulatedPilot pilot(config::LoadPilotFile(src.pilot_file), cfg.task.dt, seed, true);
    task::RollTrackingTask t(cfg.task, cond, motion);
    const auto rows = task::RunOffline(t, pilot, cfg.task.ticks());
    MotionRecord rec;
    rec.name = "closed-loop " + cond.name + " seed " + std::to_string(seed);
    rec.motion.resize(rows.size());
    for (size_t k = 0; k < rows.size(); ++k) {
      rec.motion[k].phi = rows[k].phi;
      rec.motion[k].p = rows[k].p;
      rec.motion[k].p_dot = rows[k].p_dot;
    }
    out[j] = std::move(rec);
  });
  for (const auto& f : spec.run_files) out.push_back(ReadRunMotion(f, spec.dt));
  for (const auto& f : spec.aircraft_files) out.push_back(ReadAircraftMotionCsv(f, spec.dt));
  if (out.empty()) throw InputError(spec.file + ": key 'motion': the motion set is empty");
  return out;
}

// --- parameters -------------------------------------------------------------

washout::ChainSpec ApplyParameters(const washout::ChainSpec& base, const std::vector<TuneParameter>& params,
                                   const std::vector<double>& x) {
  if (x.size() != params.size()) throw std::invalid_argument("ApplyParameters: size mismatch");
  washout::ChainSpec c = base;
  for (size_t i = 0; i < params.size(); ++i) {
    ParamRef r;
    const std::string problem = Resolve(c, params[i].path, &r);
    if (!problem.empty()) throw InputError(base.source + ": parameter '" + params[i].path + "': " + problem);
    *Ref(&c, r) = x[i];
  }
  return c;
}

double ParameterValue(const washout::ChainSpec& chain, const std::string& path) {
  ParamRef r;
  const std::string problem = Resolve(chain, path, &r);
  if (!problem.empty()) throw InputError(chain.source + ": parameter '" + path + "': " + problem);
  washout::ChainSpec c = chain;  // Ref() hands out a pointer for writing
  return *Ref(&c, r);
}

std::vector<double> RoundParameters(const std::vector<TuneParameter>& params, const std::vector<double>& x,
                                    int digits) {
  std::vector<double> y(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, x[i]);
    y[i] = std::clamp(std::strtod(buf, nullptr), params[i].lo, params[i].hi);
  }
  return y;
}

// --- evaluation -------------------------------------------------------------

RecordUse MeasureRecord(const washout::ChainSpec& chain, const platform::PlatformConfig& platform,
                        const MotionRecord& record, double dt) {
  platform::MotionSystem ms(chain, platform, dt);
  ms.Reset();
  const auto& sp = ms.platform();
  // A probe chain reports the washout's own limits (MotionSystem does not
  // expose its chain); only built when the chain has a nonlinear element.
  bool nonlinear = false;
  for (int i = 0; i < 6; ++i) nonlinear |= std::isfinite(chain.shaping.limit[static_cast<size_t>(i)]);
  for (const auto& ch : chain.channels)
    for (const auto& b : ch.blocks) nonlinear |= !b.IsLinear();
  std::optional<washout::WashoutChain> probe;
  if (nonlinear) probe.emplace(chain, dt);
  RecordUse u;
  u.name = record.name;
  u.ticks = static_cast<int64_t>(record.motion.size());
  platform::Legs prev = sp.neutral_legs();
  const double step = sp.geometry().leg_speed_max * dt;
  for (const auto& m : record.motion) {
    const auto& out = ms.Step(m);
    // Unlimited, the setpoint legs are IK(request) (limiter.h, stage 1 and 2 idle).
    const platform::Legs l = out.limited ? sp.InverseKinematics(out.washout_pose) : out.legs;
    const double su = sp.LengthUsage(l);
    const double vu = (l - prev).cwiseAbs().maxCoeff() / step;
    u.stroke = std::isnan(su) || std::isnan(u.stroke) ? kNan : std::max(u.stroke, su);
    u.speed = std::isnan(vu) || std::isnan(u.speed) ? kNan : std::max(u.speed, vu);
    prev = l;
    if (out.limited) ++u.limited_ticks;
    if (probe) {
      probe->Step(m);
      if (probe->nonlinear_active()) ++u.washout_limited_ticks;
    }
  }
  return u;
}

double FidelityCost(const TuneObjective& o, const washout::ChainSpec& chain, const platform::PlatformConfig& platform,
                    std::vector<ChannelPoint>* points) {
  const platform::MotionModelParams* model = o.actuator ? &platform.motion_model : nullptr;
  if (points) points->clear();
  double f = 0.0;
  if (o.type == ObjectiveType::kSchroeder) {
    for (const Channel c : o.channels) {
      const int i = static_cast<int>(c);
      const Complex h = LinearCueResponse(chain, model, c, o.frequency)[static_cast<size_t>(i)];
      const double g = std::abs(h), ph = std::arg(h) * kRadToDeg;
      const double dg = (1.0 - g) / o.gain_scale, dp = ph / o.phase_scale_deg;
      const double d2 = dg * dg + dp * dp;
      f += d2;
      if (points) {
        ChannelPoint p;
        p.label = ChannelName(c);
        p.gain = g;
        p.phase_deg = ph;
        p.distance = std::sqrt(d2);
        p.region = i >= 3 ? RegionOf(o.criterion_file, o.frequency, g, ph) : "";
        points->push_back(p);
      }
    }
    return f;
  }
  if (o.type == ObjectiveType::kPerceived) {
    for (const Channel c : o.channels) {
      const int i = static_cast<int>(c);
      for (const double w : o.frequencies) {
        const Response6 h = LinearCueResponse(chain, model, c, w);
        double d2 = 0.0;
        for (int out = 0; out < 6; ++out) {
          const double e =
              PerceivedError(o.perception, i, out, h[static_cast<size_t>(out)], w) / AxisThreshold(o.perception, out);
          d2 += e * e;
        }
        f += d2;
        if (points) {
          ChannelPoint p;
          p.label = std::string(ChannelName(c)) + "@" + io::FormatNumber(w);
          p.gain = std::abs(h[static_cast<size_t>(i)]);
          p.phase_deg = std::arg(h[static_cast<size_t>(i)]) * kRadToDeg;
          p.distance = std::sqrt(d2);
          points->push_back(p);
        }
      }
    }
    return f / static_cast<double>(o.channels.size() * o.frequencies.size());
  }
  for (const auto& t : o.target) {
    const Complex h = LinearCueResponse(chain, model, t.input, t.omega)[static_cast<size_t>(t.output)];
    const double g = std::abs(h), ph = std::arg(h) * kRadToDeg;
    const double dg = 20.0 * std::log10(std::max(g, 1e-9) / t.gain) / o.gain_scale_db;
    const double dp = WrapDeg(ph - t.phase_deg) / o.phase_scale_deg;
    f += dg * dg + dp * dp;
    if (points) {
      ChannelPoint p;
      p.label = std::string(ChannelName(t.input)) + "->" + SimOutputName(t.output) + "@" + io::FormatNumber(t.omega);
      p.gain = g;
      p.phase_deg = ph;
      p.distance = std::sqrt(dg * dg + dp * dp);
      points->push_back(p);
    }
  }
  return f / static_cast<double>(o.target.size());
}

Evaluation EvaluateCandidate(const TuneSpec& spec, const std::vector<MotionRecord>& records,
                             const std::vector<double>& x, double budget, int threads) {
  Evaluation e;
  e.x = x;
  e.budget = budget;
  const auto chain = ApplyParameters(spec.chain, spec.parameters, x);
  e.cost = FidelityCost(spec.objective, chain, spec.platform, &e.points);
  e.records.resize(records.size());
  ParallelFor(records.size(), std::max(1, threads),
              [&](size_t i) { e.records[i] = MeasureRecord(chain, spec.platform, records[i], spec.dt); });
  for (const auto& u : e.records) {
    e.stroke = std::isnan(u.stroke) || std::isnan(e.stroke) ? kNan : std::max(e.stroke, u.stroke);
    e.speed = std::isnan(u.speed) || std::isnan(e.speed) ? kNan : std::max(e.speed, u.speed);
    e.limited_ticks += u.limited_ticks;
    e.washout_limited_ticks += u.washout_limited_ticks;
  }
  const double knee = spec.platform.limiter.knee;
  e.feasible = e.stroke <= budget && e.speed <= knee && e.limited_ticks == 0 && std::isfinite(e.cost);
  return e;
}

bool Dominates(const Evaluation& a, const Evaluation& b) {
  return a.stroke <= b.stroke && a.cost <= b.cost && (a.stroke < b.stroke || a.cost < b.cost);
}

namespace {

bool Better(const Evaluation& a, const Evaluation& b) {
  return a.cost < b.cost || (a.cost == b.cost && a.stroke < b.stroke);
}

// One constrained optimisation for one stroke budget.
struct BudgetRun {
  const TuneSpec* spec = nullptr;
  const std::vector<MotionRecord>* records = nullptr;
  double budget = 0.0, knee = 0.0;
  int threads = 1;  // per evaluation (over records)
  bool have = false;
  Evaluation best;
  int64_t evals = 0;
  std::vector<double> last_u;
  Evaluation last;

  std::vector<double> Natural(const std::vector<double>& u) const {
    std::vector<double> x(u.size());
    for (size_t i = 0; i < u.size(); ++i) {
      const auto& p = spec->parameters[i];
      const double v = std::clamp(u[i], 0.0, 1.0);
      x[i] = p.log ? std::exp(std::log(p.lo) + v * (std::log(p.hi) - std::log(p.lo))) : p.lo + v * (p.hi - p.lo);
      x[i] = std::clamp(x[i], p.lo, p.hi);
    }
    return x;
  }
  const Evaluation& At(const std::vector<double>& u) {
    if (u == last_u && evals > 0) return last;
    last = EvaluateCandidate(*spec, *records, Natural(u), budget, threads);
    last_u = u;
    ++evals;
    if (last.feasible && (!have || Better(last, best))) {
      best = last;
      have = true;
    }
    return last;
  }
  double G(const Evaluation& e) const {
    if (!std::isfinite(e.stroke) || !std::isfinite(e.speed)) return 1e3;
    double g = std::max(e.stroke / budget, e.speed / knee) - 1.0;
    if (e.limited_ticks > 0) g = std::max(g, 1e-9);
    return g;
  }
};

double PenalisedF(unsigned n, const double* u, double*, void* data) {
  auto* b = static_cast<BudgetRun*>(data);
  const auto& e = b->At(std::vector<double>(u, u + n));
  const double g = b->G(e);
  if (!std::isfinite(e.cost)) return 1e6;
  return g > 0 ? e.cost + 10.0 + 100.0 * g : e.cost;
}
double CostF(unsigned n, const double* u, double*, void* data) {
  auto* b = static_cast<BudgetRun*>(data);
  const auto& e = b->At(std::vector<double>(u, u + n));
  return std::isfinite(e.cost) ? e.cost : 1e6;
}
double ConstraintF(unsigned n, const double* u, double*, void* data) {
  auto* b = static_cast<BudgetRun*>(data);
  return b->G(b->At(std::vector<double>(u, u + n)));
}

void RunOpt(nlopt::opt& o, std::vector<double>& u) {
  double f = 0.0;
  try {
    o.optimize(u, f);
  } catch (const nlopt::roundoff_limited&) {
  } catch (const nlopt::forced_stop&) {
  } catch (const std::invalid_argument&) {
  }
}

void Optimise(BudgetRun* b) {
  const unsigned n = static_cast<unsigned>(b->spec->parameters.size());
  const std::vector<double> lo(n, 0.0), hi(n, 1.0);
  std::vector<double> u(n, 0.5);
  {
    nlopt::opt g(nlopt::GN_DIRECT_L, n);
    g.set_lower_bounds(lo);
    g.set_upper_bounds(hi);
    g.set_min_objective(PenalisedF, b);
    g.set_maxeval(b->spec->search.global_evals);
    RunOpt(g, u);
  }
  if (b->spec->search.local_evals > 0) {
    // From the best feasible point of the global stage (else its best penalised point).
    std::vector<double> start = u;
    if (b->have) {
      start.resize(n);
      for (unsigned i = 0; i < n; ++i) {
        const auto& p = b->spec->parameters[i];
        const double x = b->best.x[i];
        start[i] =
            p.log ? (std::log(x) - std::log(p.lo)) / (std::log(p.hi) - std::log(p.lo)) : (x - p.lo) / (p.hi - p.lo);
        start[i] = std::clamp(start[i], 0.0, 1.0);
      }
    }
    nlopt::opt l(nlopt::LN_COBYLA, n);
    l.set_lower_bounds(lo);
    l.set_upper_bounds(hi);
    l.set_min_objective(CostF, b);
    l.add_inequality_constraint(ConstraintF, b, 0.0);
    l.set_maxeval(b->spec->search.local_evals);
    l.set_xtol_rel(1e-6);
    l.set_initial_step(std::vector<double>(n, 0.05));
    RunOpt(l, start);
  }
}

}  // namespace

TuneResult RunTune(const TuneSpec& spec, const std::vector<MotionRecord>& records, int threads) {
  if (records.empty()) throw InputError(spec.file + ": key 'motion': the motion set is empty");
  const auto t0 = std::chrono::steady_clock::now();
  TuneResult res;
  res.threads = Threads(threads);
  res.knee = spec.platform.limiter.knee;
  res.stroke_limit = std::min(1.0 - spec.stroke_margin, res.knee);
  const int np = spec.search.pareto_points;
  std::vector<BudgetRun> runs(static_cast<size_t>(np));
  for (int i = 0; i < np; ++i) {
    auto& b = runs[static_cast<size_t>(i)];
    b.spec = &spec;
    b.records = &records;
    b.knee = res.knee;
    // Threads left over when there are fewer budgets than threads evaluate
    // the records of one candidate in parallel.
    b.threads = std::max(1, res.threads / np);
    b.budget =
        np == 1 ? res.stroke_limit
                : spec.search.pareto_min_stroke + (res.stroke_limit - spec.search.pareto_min_stroke) * i / (np - 1.0);
  }
  // The largest budget first: it is the answer and the slowest to settle.
  ParallelFor(runs.size(), res.threads, [&](size_t j) { Optimise(&runs[runs.size() - 1 - j]); });

  std::vector<double> x0;
  for (const auto& p : spec.parameters) x0.push_back(ParameterValue(spec.chain, p.path));
  res.start = EvaluateCandidate(spec, records, x0, res.stroke_limit, res.threads);
  for (auto& b : runs) {
    res.evaluations += b.evals;
    if (b.have) {
      res.sweep.push_back(b.best);
    } else {
      Evaluation none;  // no feasible point for this budget
      none.budget = b.budget;
      none.feasible = false;
      none.cost = kNan;
      none.stroke = kNan;
      none.speed = kNan;
      res.sweep.push_back(none);
    }
  }
  // Best: the lowest cost among every budget's result (each meets s_max),
  // then rounded for the file and re-evaluated; the start counts too.
  const Evaluation* best = nullptr;
  for (const auto& e : res.sweep)
    if (e.feasible && (!best || Better(e, *best))) best = &e;
  if (res.start.feasible && (!best || Better(res.start, *best))) best = &res.start;
  if (!best)
    throw InputError(spec.file + ": no parameter set within the bounds keeps the limiter idle and the stroke within " +
                     io::FormatNumber(res.stroke_limit) + " on every record (smallest found: the chain as given uses " +
                     io::FormatNumber(res.start.stroke) + ")");
  res.best = *best;
  for (int digits : {4, 6}) {
    auto e = EvaluateCandidate(spec, records, RoundParameters(spec.parameters, best->x, digits), res.stroke_limit,
                               res.threads);
    ++res.evaluations;
    if (e.feasible) {
      res.best = std::move(e);
      break;
    }
  }
  res.best.budget = res.stroke_limit;
  // Front: feasible, non-dominated, no duplicates, by stroke.
  for (size_t i = 0; i < res.sweep.size(); ++i) {
    const auto& a = res.sweep[i];
    if (!a.feasible) continue;
    bool keep = true;
    for (size_t j = 0; j < res.sweep.size() && keep; ++j) {
      const auto& b = res.sweep[j];
      if (j == i || !b.feasible) continue;
      if (Dominates(b, a) || (j < i && b.stroke == a.stroke && b.cost == a.cost)) keep = false;
    }
    if (keep) res.front.push_back(i);
  }
  std::sort(res.front.begin(), res.front.end(),
            [&](size_t a, size_t b) { return res.sweep[a].stroke < res.sweep[b].stroke; });
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

// --- output -----------------------------------------------------------------

std::string ChainToYaml(const washout::ChainSpec& c, const std::string& comment) {
  std::ostringstream y;
  std::istringstream in(comment);
  for (std::string line; std::getline(in, line);) y << "# " << line << "\n";
  y << "pilot_reference_point:\n  aircraft: [" << io::FormatNumber(c.aircraft_point[0]) << ", "
    << io::FormatNumber(c.aircraft_point[1]) << ", " << io::FormatNumber(c.aircraft_point[2]) << "]   # m\n  cabin: ["
    << io::FormatNumber(c.cabin_point[0]) << ", " << io::FormatNumber(c.cabin_point[1]) << ", "
    << io::FormatNumber(c.cabin_point[2]) << "]      # m\n";
  y << "scale: {";
  for (int i = 0; i < 6; ++i)
    y << (i ? ", " : "") << kShapingNames[i] << ": " << io::FormatNumber(c.shaping.scale[static_cast<size_t>(i)]);
  y << "}\n";
  bool any = false;
  for (int i = 0; i < 6; ++i) any |= std::isfinite(c.shaping.limit[static_cast<size_t>(i)]);
  if (any) {
    y << "limit: {";
    bool first = true;
    for (int i = 0; i < 6; ++i) {
      const double l = c.shaping.limit[static_cast<size_t>(i)];
      if (!std::isfinite(l)) continue;
      y << (first ? "" : ", ") << kShapingNames[i] << ": " << io::FormatNumber(l);
      first = false;
    }
    y << "}   # m/s^2, rad/s\n";
  }
  y << "channels:\n";
  using T = washout::BlockSpec::Type;
  for (const auto& ch : c.channels) {
    y << "  - name: " << ch.name << "\n    input: " << washout::InputName(ch.input)
      << "\n    output: " << washout::OutputName(ch.output) << "\n    blocks:\n";
    for (const auto& b : ch.blocks) {
      y << "      - {type: ";
      switch (b.type) {
        case T::kGain:
          y << "gain, k: " << io::FormatNumber(b.k);
          break;
        case T::kHighPass:
          y << "high_pass, order: " << b.order << ", omega: " << io::FormatNumber(b.omega);
          if (b.order >= 2) y << ", zeta: " << io::FormatNumber(b.zeta);
          if (b.order == 3) y << ", omega_b: " << io::FormatNumber(b.omega_b);
          y << ", k: " << io::FormatNumber(b.k);
          break;
        case T::kLowPass:
          y << "low_pass, order: " << b.order << ", omega: " << io::FormatNumber(b.omega);
          if (b.order == 2) y << ", zeta: " << io::FormatNumber(b.zeta);
          y << ", k: " << io::FormatNumber(b.k);
          break;
        case T::kIntegrator:
          y << "integrator";
          break;
        case T::kRateLimit:
          y << "rate_limit, rate: " << io::FormatNumber(b.rate);
          break;
        case T::kMagnitudeLimit:
          y << "magnitude_limit, limit: " << io::FormatNumber(b.limit);
          break;
      }
      y << "}\n";
    }
  }
  return y.str();
}

bool AsEq1Condition(const washout::ChainSpec& c, washout::Condition* out) {
  if (c.channels.size() != 1) return false;
  const auto& ch = c.channels[0];
  if (ch.input != washout::Input::kPhi || ch.output != washout::kRoll || ch.blocks.size() != 1) return false;
  for (int i = 0; i < 6; ++i)
    if (c.shaping.scale[static_cast<size_t>(i)] != 1.0 || std::isfinite(c.shaping.limit[static_cast<size_t>(i)]))
      return false;
  if (!c.aircraft_point.isZero()) return false;
  const auto& b = ch.blocks[0];
  washout::Condition cond;
  if (b.type == washout::BlockSpec::Type::kHighPass && b.order == 1) {
    cond.K = b.k;
    cond.omega = b.omega;
  } else if (b.type == washout::BlockSpec::Type::kGain) {
    cond.K = b.k;
    cond.omega = 0.0;
  } else {
    return false;
  }
  if (cond.K < 0) return false;
  cond.name = "k" + io::FormatNumber(cond.K) + "-w" + io::FormatNumber(cond.omega);
  *out = cond;
  return true;
}

}  // namespace cybercue::cueing
