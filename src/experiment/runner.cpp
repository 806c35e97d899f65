#include "cybercue/experiment/runner.h"
#include "cybercue/transport/host_log.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"
#include "cybercue/experiment/report.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/ident/runs.h"
#include "cybercue/ident/washout_fit.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/experiment_config.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kUnitFormat = "cybercue-experiment-unit 3";

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}


std::string Num(double v) {
  char buf[40];
  const int n = io::FormatDouble(buf, sizeof buf, v);
  return std::string(buf, static_cast<size_t>(n));
}

std::string Hex(uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool HasMotion(const washout::Condition& c) { return !washout::IsNoMotion(c); }

// The pilot in pilot-file form (usable with cybercue simulate --pilot).
std::string PilotYaml(const pilot::PilotParams& p) {
  std::ostringstream os;
  os << "# True parameters of this simulated subject and condition (from the plan).\n"
     << "K_v: " << Num(p.K_v) << "\nT_L: " << Num(p.T_L) << "\ntau_v: " << Num(p.tau_v)
     << "\nK_m: " << Num(p.K_m) << "\ntau_m: " << Num(p.tau_m) << "\nomega_nm: " << Num(p.omega_nm)
     << "\nzeta_nm: " << Num(p.zeta_nm) << "\nremnant:\n  K_n: " << Num(p.remnant.K_n)
     << "\n  T_n: " << Num(p.remnant.T_n) << "\n";
  return os.str();
}

// --------------------------------------------------------------- progress

class Progress {
 public:
  Progress(int mode, int units, double total_work) : units_(units), total_(total_work) {
    if (mode < 0) mode = isatty(fileno(stderr)) ? 2 : 1;
    mode_ = mode;
    start_ = Clock::now();
  }
  void Work(double w) {
    std::lock_guard<std::mutex> lock(mu_);
    done_ += w;
    if (mode_ == 2) DrawBar("");
  }
  void UnitDone(const UnitSummary& u) {
    std::lock_guard<std::mutex> lock(mu_);
    ++units_done_;
    if (mode_ == 1) {
      std::fprintf(stderr, "experiment: %d/%d %s/%s %s%s\n", units_done_, units_, u.subject.c_str(),
                   u.condition.c_str(), u.reused ? "up to date, skipped" : "done",
                   u.reused ? "" : (" in " + Fixed(u.seconds, 1) + " s, ETA " + Eta()).c_str());
      std::fflush(stderr);
    } else if (mode_ == 2) {
      DrawBar(u.subject + "/" + u.condition);
    }
  }
  void Finish() {
    std::lock_guard<std::mutex> lock(mu_);
    if (mode_ == 2) std::fprintf(stderr, "\n");
  }
  void Note(const std::string& s) {
    std::lock_guard<std::mutex> lock(mu_);
    if (mode_ == 0) return;
    if (mode_ == 2) std::fprintf(stderr, "\r\033[K");
    std::fprintf(stderr, "experiment: %s\n", s.c_str());
  }

 private:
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
    std::fprintf(stderr, "\r\033[K[%s] %3.0f%%  %d/%d units  elapsed %.0f s  ETA %s  %s", bar.c_str(),
                 100 * f, units_done_, units_, Seconds(start_, Clock::now()), Eta().c_str(),
                 last.c_str());
    std::fflush(stderr);
  }

  int mode_ = 1;
  int units_ = 0, units_done_ = 0;
  double total_ = 0, done_ = 0;
  Clock::time_point start_;
  std::mutex mu_;
};

// Work weights for the ETA: one simulated or read run = 1, one
// identification = kIdentifyWeight (measured ratio, rounded).
constexpr double kIdentifyWeight = 4.0;

// --------------------------------------------------------------- one unit

struct Context {
  const ExperimentOptions* options = nullptr;
  const io::ExperimentConfig* cfg = nullptr;
  const Plan* plan = nullptr;
  std::string config_bytes;      // experiment config and platform file bytes
  const task::MotionSetup* motion = nullptr;  // as `cybercue simulate` without --platform/--washout
  Progress* progress = nullptr;
};

fs::path UnitDir(const std::string& out, const Unit& u) {
  return fs::path(out) / "units" / u.subject / u.condition.name;
}

ident::Options IdentOptions(const Context& ctx, const Unit& u) {
  ident::Options o;
  o.model = HasMotion(u.condition) ? ident::ModelKind::kMultimodal : ident::ModelKind::kVisual;
  o.window_start = ctx.cfg->task.duration - ctx.cfg->task.window;
  o.seed = IdentifySeed(ctx.plan->seed, u.subject, u.condition.name);
  return o;
}

// Hash of everything a unit's result depends on (see docs/experiment.md).
uint64_t UnitInputHash(const Context& ctx, const Unit& u) {
  std::ostringstream os;
  os << kUnitFormat << "\nconfig:" << ctx.config_bytes << "\ncondition:" << u.condition.name << ","
     << Num(u.condition.K) << "," << Num(u.condition.omega) << "\n";
  const auto io = IdentOptions(ctx, u);
  os << "identify:" << ident::ToString(io.model) << "," << Num(io.window_start) << "," << io.seed
     << "," << static_cast<int>(io.global_method) << "," << io.max_global_evaluations << ","
     << io.noise_ar_order << "," << static_cast<int>(io.initial_state);
  for (int i = 0; i < ident::kNumParams; ++i) os << "," << Num(io.bounds.lo[i]) << "," << Num(io.bounds.hi[i]);
  os << "\n";
  uint64_t h = Fnv1a(os.str());
  if (u.pilot) {
    const auto& p = *u.pilot;
    std::ostringstream ps;
    ps << "pilot:" << Num(p.K_v) << "," << Num(p.T_L) << "," << Num(p.tau_v) << "," << Num(p.K_m)
       << "," << Num(p.tau_m) << "," << Num(p.omega_nm) << "," << Num(p.zeta_nm) << ","
       << Num(p.remnant.K_n) << "," << Num(p.remnant.T_n) << "\nreps:" << ctx.plan->repetitions;
    for (int r = 1; r <= ctx.plan->repetitions; ++r)
      ps << "," << RunSeed(ctx.plan->seed, u.subject, u.condition.name, r);
    h = Fnv1a(ps.str(), h);
  } else {
    for (const auto& f : u.files) {
      h = Fnv1a("file:" + fs::path(f).filename().string() + "\n", h);
      h = Fnv1a(ReadFileBytes(f), h);
    }
  }
  return h;
}

double JsonValue(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return kNaN;
  return n.as<double>();
}

// A finished unit with the same input hash, or false.
bool LoadFinished(const fs::path& file, uint64_t hash, UnitSummary* out) {
  if (!fs::exists(file)) return false;
  try {
    const YAML::Node n = YAML::LoadFile(file.string());
    if (n["format"].as<std::string>() != kUnitFormat) return false;
    if (n["input_hash"].as<std::string>() != Hex(hash)) return false;
    for (size_t i = 0; i < kSummaryColumns.size(); ++i)
      out->values[i] = JsonValue(n["summary"][kSummaryColumns[i]]);
    out->model = n["model"].as<std::string>();
    out->runs = n["runs"].as<int>();
    out->true_vaf_single_run = JsonValue(n["true_vaf_single_run"]);
  } catch (const std::exception&) {
    return false;  // unreadable marker: redo the unit
  }
  out->reused = true;
  return true;
}

void WriteUnitJson(const fs::path& file, uint64_t hash, const Unit& u, const UnitSummary& s,
                   const std::vector<std::string>& runs, const std::vector<uint64_t>& seeds,
                   uint64_t ident_seed) {
  std::ostringstream os;
  os << "{\n  \"format\": " << JsonString(kUnitFormat) << ",\n  \"input_hash\": " << JsonString(Hex(hash))
     << ",\n  \"subject\": " << JsonString(u.subject) << ",\n  \"condition\": " << JsonString(u.condition.name)
     << ",\n  \"model\": " << JsonString(s.model) << ",\n  \"runs\": " << s.runs << ",\n  \"run_files\": [";
  for (size_t i = 0; i < runs.size(); ++i) os << (i ? ", " : "") << JsonString(runs[i]);
  os << "],\n  \"remnant_seeds\": [";
  for (size_t i = 0; i < seeds.size(); ++i) os << (i ? ", " : "") << seeds[i];
  os << "],\n  \"identify_seed\": " << ident_seed
     << ",\n  \"true_vaf_single_run\": " << JsonNumber(s.true_vaf_single_run)
     << ",\n  \"seconds\": " << JsonNumber(s.seconds) << ",\n  \"summary\": {";
  for (size_t i = 0; i < kSummaryColumns.size(); ++i)
    os << (i ? ", " : "") << "\"" << kSummaryColumns[i] << "\": " << JsonNumber(s.values[i]);
  os << "}\n}\n";
  io::WriteTextFile(file.string(), os.str());
}

std::vector<task::RunRow> ToRows(const io::RunData& d) {
  std::vector<task::RunRow> rows(d.size());
  for (size_t k = 0; k < d.size(); ++k) {
    auto& r = rows[k];
    r.k = static_cast<int64_t>(k);
    r.t = d.t[k];
    r.ft = d.ft[k];
    r.fd = d.fd[k];
    r.phi = d.phi[k];
    r.e = d.e[k];
    r.phi_w = d.phi_w[k];
    r.u = d.u[k];
  }
  return rows;
}

// The fitted model's frequency responses on a log grid, 0.1..30 rad/s.
void WriteModelBode(const fs::path& file, const pilot::PilotParams& p, bool motion) {
  std::ostringstream os;
  os << "omega,hpv_re,hpv_im,hpm_re,hpm_im\n";
  constexpr int kPoints = 300;
  for (int i = 0; i < kPoints; ++i) {
    const double w = 0.1 * std::pow(300.0, static_cast<double>(i) / (kPoints - 1));
    const auto v = pilot::Hpv(p, w);
    os << Num(w) << "," << Num(v.real()) << "," << Num(v.imag()) << ",";
    if (motion) {
      const auto m = pilot::Hpm(p, w);
      os << Num(m.real()) << "," << Num(m.imag()) << "\n";
    } else {
      os << "nan,nan\n";
    }
  }
  io::WriteTextFile(file.string(), os.str());
}

UnitSummary RunUnit(const Context& ctx, const Unit& u) {
  const auto t0 = Clock::now();
  const auto& task = ctx.cfg->task;
  const Plan& plan = *ctx.plan;
  UnitSummary s;
  s.subject = u.subject;
  s.condition = u.condition.name;
  const fs::path dir = UnitDir(ctx.options->out_dir, u);
  const fs::path marker = dir / "unit.json";
  const uint64_t hash = UnitInputHash(ctx, u);
  const int nruns = u.pilot ? plan.repetitions : static_cast<int>(u.files.size());
  if (!ctx.options->force && LoadFinished(marker, hash, &s)) {
    ctx.progress->Work(nruns + kIdentifyWeight);
    return s;
  }
  fs::create_directories(dir);
  fs::remove(marker);  // stale or forced: the unit is unfinished until rewritten

  // 1. Runs: simulate (and write, in the simulate command's format) or read.
  std::vector<std::string> files;
  std::vector<uint64_t> seeds;
  std::vector<double> true_vaf;
  const size_t wb = static_cast<size_t>(task.ticks() - task.window_ticks());
  if (u.pilot) {
    io::WriteTextFile((dir / "pilot.yaml").string(), PilotYaml(*u.pilot));
    for (int r = 1; r <= plan.repetitions; ++r) {
      const uint64_t seed = RunSeed(plan.seed, u.subject, u.condition.name, r);
      task::RollTrackingTask tk(task, u.condition, *ctx.motion);
      pilot::SimulatedPilot pilot(*u.pilot, task.dt, seed, true);
      // Remnant part of u, for the true single-run VAF (diagnostic only).
      struct Recorder final : task::StickSource {
        pilot::SimulatedPilot* p;
        std::vector<double> n;
        void Reset() override { p->Reset(); n.clear(); }
        double Next(const task::Observation& o) noexcept override {
          const double v = p->Next(o);
          n.push_back(p->last_remnant());
          return v;
        }
      } rec;
      rec.p = &pilot;
      rec.n.reserve(static_cast<size_t>(task.ticks()));
      const auto rows = task::RunOffline(tk, rec, task.ticks());
      double sn = 0, su = 0, mu = 0;
      for (size_t k = wb; k < rows.size(); ++k) mu += rows[k].u;
      mu /= static_cast<double>(rows.size() - wb);
      for (size_t k = wb; k < rows.size(); ++k) {
        sn += rec.n[k] * rec.n[k];
        su += (rows[k].u - mu) * (rows[k].u - mu);
      }
      true_vaf.push_back(100.0 * (1.0 - sn / su));
      const std::string f = (dir / ("rep" + std::to_string(r) + ".csv")).string();
      io::WriteRunCsv(f, rows);
      files.push_back(f);
      seeds.push_back(seed);
      ctx.progress->Work(1);
    }
  } else {
    files = u.files;
  }
  // Both paths identify what the files hold, so simulated and recorded runs
  // of the same plan give the same summary.
  std::vector<io::RunData> runs;
  for (const auto& f : files) {
    runs.push_back(std::filesystem::path(f).extension() == ".lcm" ? transport::ReadHostLog(f)
                                                                  : io::ReadRunCsv(f));
    runs.back().table = {};  // every column is in the vectors already
    if (!u.pilot) ctx.progress->Work(1);
  }
  // Every run has the config's length (a truncated run is an error, issue 12)
  // and all were flown with one washout (Eq. (1) fitted to phi and phi_w).
  std::vector<ident::WashoutEstimate> washouts;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int64_t>(runs[i].size()) < task.ticks())
      throw InputError(files[i] + ": " + std::to_string(runs[i].size()) + " samples, fewer than the " +
                       std::to_string(task.ticks()) + " of the experiment config's run (a truncated run?)");
    washouts.push_back(ident::EstimateWashout(runs[i].phi, runs[i].phi_w, task.dt));
  }
  ident::CheckSameWashout(files, washouts);

  // 2. Average sample by sample.
  const io::RunData avg = AverageRuns(runs);
  io::WriteRunCsv((dir / "average.csv").string(), ToRows(avg));
  const size_t wbegin = avg.size() - static_cast<size_t>(task.window_ticks());
  double rms_e = 0, rms_u = 0;
  for (const auto& r : runs) {
    rms_e += Rms(r.e, wbegin) * kRadToDeg;
    rms_u += Rms(r.u, wbegin) * kRadToDeg;
  }
  rms_e /= static_cast<double>(runs.size());
  rms_u /= static_cast<double>(runs.size());

  // 3. Identify the model that fits the condition.
  const bool motion = HasMotion(u.condition);
  const ident::Options iopt = IdentOptions(ctx, u);
  const ident::Data idata = ident::PrepareData(ident::ToRunSignals({avg}), iopt);
  const ident::Result res = ident::Identify(idata, iopt);
  ident::WriteResultJson((dir / "ident.json").string(), res);
  ctx.progress->Work(kIdentifyWeight);

  // 4. Describing functions at the forcing frequencies (the identifier's
  // estimator, as `cybercue frf`) and the fitted model's curves, for the figures.
  const auto frf = ident::EstimateFrf(idata, task.target.omega, task.disturbance.omega);
  io::WriteTextFile((dir / "frf.csv").string(), ident::FrfCsv(frf, &res.params, motion));
  WriteModelBode(dir / "model_bode.csv", res.params, motion);

  const auto& p = res.params;
  s.model = ident::ToString(res.model);
  s.runs = static_cast<int>(runs.size());
  s.values = {p.K_v, p.T_L, p.tau_v, motion ? p.K_m : kNaN, motion ? p.tau_m : kNaN, p.omega_nm,
              p.zeta_nm, res.vaf.total, res.vaf.visual, motion ? res.vaf.motion : kNaN,
              motion ? res.vaf.visual_partial : kNaN, motion ? res.vaf.motion_partial : kNaN, rms_e, rms_u};
  double tv = 0;
  for (double v : true_vaf) tv += v;
  s.true_vaf_single_run = true_vaf.empty() ? kNaN : tv / static_cast<double>(true_vaf.size());
  s.seconds = Seconds(t0, Clock::now());
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(u.pilot ? fs::path(f).filename().string() : f);
  WriteUnitJson(marker, hash, u, s, names, seeds, iopt.seed);
  return s;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') q += "'\\''";
    else q += c;
  }
  return q + "'";
}

std::string DefaultPython() {
  if (const char* e = std::getenv("CYBERCUE_PYTHON"); e && *e) return e;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";  // Debian's, with matplotlib
  return "python3";
}

std::string DefaultPlotScript() {
  if (const char* e = std::getenv("CYBERCUE_PLOT_SCRIPT"); e && *e) return e;
  return (fs::path(CYBERCUE_SOURCE_CONFIG_DIR).parent_path() / "scripts" / "plot_experiment.py").string();
}

}  // namespace

double Rms(const std::vector<double>& x, size_t begin) {
  double acc = 0;
  for (size_t k = begin; k < x.size(); ++k) acc += x[k] * x[k];
  return std::sqrt(acc / static_cast<double>(x.size() - begin));
}

io::RunData AverageRuns(const std::vector<io::RunData>& runs) {
  if (runs.empty()) throw InputError("average: no runs");
  const auto& r0 = runs.front();
  io::RunData a;
  a.file = r0.file;
  a.t = r0.t;
  a.ft = r0.ft;
  a.fd = r0.fd;
  const size_t n = r0.size();
  a.phi.assign(n, 0.0);
  a.e.assign(n, 0.0);
  a.phi_w.assign(n, 0.0);
  a.u.assign(n, 0.0);
  for (const auto& r : runs) {
    if (r.size() != n)
      throw InputError(r.file + ": " + std::to_string(r.size()) + " samples, " + r0.file + " has " +
                       std::to_string(n) + "; runs of one subject and condition must match");
    for (size_t k = 0; k < n; ++k) {
      const double tol = 1e-9 * std::max(1.0, std::fabs(r0.t[k]));
      if (std::fabs(r.t[k] - r0.t[k]) > tol)
        throw InputError(r.file + ": sample " + std::to_string(k) + " at t = " + Num(r.t[k]) +
                         " s, " + r0.file + " has " + Num(r0.t[k]) + " s");
      if (std::fabs(r.ft[k] - r0.ft[k]) > 1e-9 || std::fabs(r.fd[k] - r0.fd[k]) > 1e-9)
        throw InputError(r.file + ": forcing functions differ from " + r0.file + " at t = " +
                         Num(r.t[k]) + " s (runs to average must share ft and fd)");
      a.phi[k] += r.phi[k];
      a.e[k] += r.e[k];
      a.phi_w[k] += r.phi_w[k];
      a.u[k] += r.u[k];
    }
  }
  const double inv = 1.0 / static_cast<double>(runs.size());
  for (size_t k = 0; k < n; ++k) {
    a.phi[k] *= inv;
    a.e[k] *= inv;
    a.phi_w[k] *= inv;
    a.u[k] *= inv;
  }
  return a;
}

ExperimentResult RunExperiment(const ExperimentOptions& options) {
  const auto t_start = Clock::now();
  if (options.out_dir.empty()) throw InputError("--out: empty");
  const std::string cfg_file =
      options.config_file.empty() ? io::DefaultExperimentFile() : options.config_file;
  const io::ExperimentConfig cfg = io::LoadExperimentConfig(cfg_file);
  ExperimentResult result;
  result.plan = LoadPlan(options.plan_file, cfg);  // every plan error before any work
  const Plan& plan = result.plan;
  fs::create_directories(options.out_dir);
  io::WriteTextFile((fs::path(options.out_dir) / "plan.yaml").string(), ReadFileBytes(options.plan_file));

  int jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(plan.units.size())));

  double total_work = 0;
  for (const auto& u : plan.units)
    total_work += (u.pilot ? plan.repetitions : static_cast<int>(u.files.size())) + kIdentifyWeight;
  Progress progress(options.progress, static_cast<int>(plan.units.size()), total_work);
  Context ctx;
  ctx.options = &options;
  ctx.cfg = &cfg;
  ctx.plan = &plan;
  ctx.config_bytes = ReadFileBytes(cfg.file);
  if (!cfg.platform_file.empty()) ctx.config_bytes += "\nplatform:" + ReadFileBytes(cfg.platform_file);
  const task::MotionSetup motion = io::LoadMotionSetup(cfg, "", "");
  ctx.motion = &motion;
  ctx.progress = &progress;

  result.units.resize(plan.units.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mu;
  auto worker = [&] {
    for (;;) {
      if (failed) return;
      const size_t i = next++;
      if (i >= plan.units.size()) return;
      try {
        result.units[i] = RunUnit(ctx, plan.units[i]);
        progress.UnitDone(result.units[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mu);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  progress.Finish();
  if (error) std::rethrow_exception(error);
  result.seconds = Seconds(t_start, Clock::now());
  for (const auto& u : result.units) result.reused += u.reused ? 1 : 0;

  // Outputs.
  const fs::path out(options.out_dir);
  WriteSummaryCsv((out / "summary.csv").string(), result.units);
  const auto stats = ComputeStats(plan, result.units);
  WriteStatsJson((out / "stats.json").string(), plan, stats);
  WriteCriterionJson((out / "criterion.json").string(), cfg, plan);

  std::vector<std::string> figures;
  if (options.figures) {
    const std::string py = options.python.empty() ? DefaultPython() : options.python;
    const std::string script = options.plot_script.empty() ? DefaultPlotScript() : options.plot_script;
    if (!fs::exists(script)) {
      result.figures_note = "plot script not found: " + script;
    } else {
      const std::string cmd = Quote(py) + " " + Quote(script) + " " + Quote(options.out_dir);
      const int rc = std::system(cmd.c_str());
      if (rc != 0) result.figures_note = "plot script failed (exit " + std::to_string(rc) + "): " + cmd;
      else result.figures_written = true;
    }
    if (!result.figures_note.empty()) progress.Note(result.figures_note);
  } else {
    result.figures_note = "figures skipped (--no-figures)";
  }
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
