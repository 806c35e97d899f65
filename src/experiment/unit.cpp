#include "cybercue/experiment/unit.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "cybercue/error.h"
#include "cybercue/ident/runs.h"
#include "cybercue/ident/washout_fit.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/units.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

bool HasMotion(const washout::Condition& c) { return !washout::IsNoMotion(c); }

// The pilot in pilot-file form (usable with cybercue simulate --pilot).
std::string PilotYaml(const pilot::PilotParams& p) {
  std::ostringstream os;
  os << "# True parameters of this simulated subject and condition (from the plan).\n"
     << "K_v: " << io::FormatNumber(p.K_v) << "\nT_L: " << io::FormatNumber(p.T_L)
     << "\ntau_v: " << io::FormatNumber(p.tau_v) << "\nK_m: " << io::FormatNumber(p.K_m)
     << "\ntau_m: " << io::FormatNumber(p.tau_m) << "\nomega_nm: " << io::FormatNumber(p.omega_nm)
     << "\nzeta_nm: " << io::FormatNumber(p.zeta_nm) << "\nremnant:\n  K_n: " << io::FormatNumber(p.remnant.K_n)
     << "\n  T_n: " << io::FormatNumber(p.remnant.T_n) << "\n";
  return os.str();
}

// The same for a pilot-model file's subject: the file and its parameters by
// the file's names.
std::string StructuredPilotYaml(const pilot::ModelStructure& m, const std::vector<double>& v,
                                const pilot::RemnantParams& remnant) {
  std::ostringstream os;
  os << "# True parameters of this simulated subject and condition (from the plan).\n"
     << "model: " << m.source << "\n";
  for (size_t i = 0; i < m.params.size(); ++i) os << m.params[i].name << ": " << io::FormatNumber(v[i]) << "\n";
  os << "remnant:\n  K_n: " << io::FormatNumber(remnant.K_n) << "\n  T_n: " << io::FormatNumber(remnant.T_n) << "\n";
  return os.str();
}

// The fitted model's frequency responses on a log grid, 0.1..30 rad/s.
std::string ModelBodeCsv(const pilot::PilotParams& p, bool motion) {
  std::ostringstream os;
  os << "omega,hpv_re,hpv_im,hpm_re,hpm_im\n";
  constexpr int kPoints = 300;
  for (int i = 0; i < kPoints; ++i) {
    const double w = 0.1 * std::pow(300.0, static_cast<double>(i) / (kPoints - 1));
    const auto v = pilot::Hpv(p, w);
    os << io::FormatNumber(w) << "," << io::FormatNumber(v.real()) << "," << io::FormatNumber(v.imag()) << ",";
    if (motion) {
      const auto m = pilot::Hpm(p, w);
      os << io::FormatNumber(m.real()) << "," << io::FormatNumber(m.imag()) << "\n";
    } else {
      os << "nan,nan\n";
    }
  }
  return os.str();
}

// The same for a pilot-model structure at values v (hpm: its motion channel,
// NaN without one).
std::string ModelBodeCsv(const pilot::ModelStructure& m, const std::vector<double>& v) {
  std::ostringstream os;
  os << "omega,hpv_re,hpv_im,hpm_re,hpm_im\n";
  constexpr int kPoints = 300;
  const int vc = m.visual_channel(), mc = m.motion_channel();
  for (int i = 0; i < kPoints; ++i) {
    const double w = 0.1 * std::pow(300.0, static_cast<double>(i) / (kPoints - 1));
    const auto h = pilot::ChannelResponse(m, vc, v, w);
    os << io::FormatNumber(w) << "," << io::FormatNumber(h.real()) << "," << io::FormatNumber(h.imag()) << ",";
    if (mc >= 0) {
      const auto g = pilot::ChannelResponse(m, mc, v, w);
      os << io::FormatNumber(g.real()) << "," << io::FormatNumber(g.imag()) << "\n";
    } else {
      os << "nan,nan\n";
    }
  }
  return os.str();
}

}  // namespace

std::string UnitDir(const std::string& out_dir, const Unit& u) {
  return (fs::path(out_dir) / "units" / u.subject / u.condition.name).string();
}

ident::Options UnitIdentifyOptions(const UnitSetup& setup, const Unit& u) {
  const auto& task = setup.TaskFor(u);
  ident::Options o = setup.identify;
  // The model the condition fits, unless the visual one is asked for: the
  // motion channel is not identifiable without motion (phi_w = 0).
  if (o.model != ident::ModelKind::kVisual)
    o.model = HasMotion(u.condition) ? ident::ModelKind::kMultimodal : ident::ModelKind::kVisual;
  if (!o.window_start_explicit) o.window_start = task.duration - task.window;
  // The identifier's short-run rule (as `cybercue identify`): every run has
  // the config's length, unless the window start is explicit and the window
  // spans the forcing's common period.
  o.run_ticks = static_cast<long>(task.ticks());
  ident::ApplyTaskForcing(&o, task);
  o.seed = IdentifySeed(setup.seed, u.subject, u.condition.name);
  return o;
}

Repetition SimulateRepetition(const UnitSetup& setup, const Unit& u, int repetition) {
  const auto& task = setup.TaskFor(u);
  if (!u.pilot)
    throw std::invalid_argument("SimulateRepetition: unit " + u.subject + "/" + u.condition.name +
                                " is recorded, not simulated");
  Repetition rep;
  rep.index = repetition;
  rep.seed = RunSeed(setup.seed, u.subject, u.condition.name, repetition);
  task::RollTrackingTask tk(task, u.condition, setup.MotionFor(u));
  // The plan's pilot: the seed's Fig. 4, or a pilot-model file's structure.
  std::optional<pilot::SimulatedPilot> seed_pilot;
  std::optional<pilot::StructuredPilot> structured;
  if (u.pilot_model)
    structured.emplace(*u.pilot_model, u.pilot_values, u.pilot->remnant, task.dt, rep.seed, true);
  else
    seed_pilot.emplace(*u.pilot, task.dt, rep.seed, true);
  // Remnant part of u, for the true single-run VAF (diagnostic only).
  // The condition's display shows display_gain * e: the pilot perceives that.
  struct Recorder final : task::StickSource {
    task::StickSource* p = nullptr;
    const pilot::SimulatedPilot* sp = nullptr;  // one of the two, for its remnant
    const pilot::StructuredPilot* st = nullptr;
    double display_gain = 1.0;
    std::vector<double> n;
    void Reset() override {
      p->Reset();
      n.clear();
    }
    double Next(const task::Observation& o) noexcept override {
      double v;
      if (display_gain == 1.0) {
        v = p->Next(o);
      } else {
        task::Observation shown = o;
        shown.e = display_gain * o.e;
        v = p->Next(shown);
      }
      n.push_back(st ? st->last_remnant() : sp->last_remnant());
      return v;
    }
  } rec;
  if (structured) {
    rec.p = &*structured;
    rec.st = &*structured;
  } else {
    rec.p = &*seed_pilot;
    rec.sp = &*seed_pilot;
  }
  if (u.settings) rec.display_gain = u.settings->display_gain;
  rec.n.reserve(static_cast<size_t>(task.ticks()));
  rep.rows = task::RunOffline(tk, rec, task.ticks());
  const size_t wb = static_cast<size_t>(task.ticks() - task.window_ticks());
  const auto& rows = rep.rows;
  double sn = 0, su = 0, mu = 0;
  for (size_t k = wb; k < rows.size(); ++k) mu += rows[k].u;
  mu /= static_cast<double>(rows.size() - wb);
  for (size_t k = wb; k < rows.size(); ++k) {
    sn += rec.n[k] * rec.n[k];
    su += (rows[k].u - mu) * (rows[k].u - mu);
  }
  rep.true_vaf = 100.0 * (1.0 - sn / su);
  return rep;
}

UnitAnalysis AnalyzeUnit(const UnitSetup& setup, const Unit& u, const std::vector<io::RunData>& runs) {
  const auto& task = setup.TaskFor(u);
  if (runs.empty()) throw InputError(u.subject + "/" + u.condition.name + ": no runs");
  // Every run has the config's length, or holds the measurement window
  // (a record of the window alone, or cut from a longer run: identified over
  // its last measurement_window_s, as `identify`; a truncated run shorter
  // than the window is an error), and all were flown with one washout
  // (Eq. (1) fitted to phi and phi_w).
  ident::Options iopt = UnitIdentifyOptions(setup, u);
  ident::ApplyRecordWindow(&iopt, ident::ToRunSignals(runs), task);
  std::vector<std::string> files;
  std::vector<ident::WashoutEstimate> washouts;
  for (const auto& r : runs) {
    files.push_back(r.name);
    // (A window start, explicit or the record's, leaves short runs to the identifier's rule.)
    if (!iopt.window_start_explicit && static_cast<int64_t>(r.size()) < task.ticks())
      throw InputError(r.name + ": " + std::to_string(r.size()) + " samples, fewer than the " +
                       std::to_string(task.ticks()) + " of the experiment config's run (a truncated run?)");
    washouts.push_back(ident::EstimateWashout(r.phi, r.phi_w, task.dt));
  }
  // A condition flown with a chain file of the plan: the experiment flew
  // every run with that file, and Eq. (1) is not its signature (a planner's
  // fit differs from run to run), so the check is the provenance itself.
  iopt.check_same_washout = u.washout_file.empty();
  if (iopt.check_same_washout) ident::CheckSameWashout(files, washouts);

  UnitAnalysis a;
  // Average sample by sample (the identifier's one averaging).
  a.average = ident::AverageRuns(runs);

  // Identify the model that fits the condition.
  // The identifier gets the runs themselves and averages them (the same
  // AverageRunSignals as a.average, bit for bit), so its result knows how many
  // runs were averaged: K_n_single_run = K_n sqrt(runs), ident.json "runs",
  // and the washout fitted to each run.
  a.data = ident::PrepareData(ident::ToRunSignals(runs), iopt);
  a.result = ident::Identify(a.data, iopt);
  const bool motion = a.result.model == ident::ModelKind::kMultimodal;
  // rms_e, rms_u over the identification's measurement window of each run.
  const size_t wbegin = a.data.window_begin;
  double rms_e = 0, rms_u = 0;
  for (const auto& r : runs) {
    rms_e += Rms(r.e, wbegin) * kRadToDeg;
    rms_u += Rms(r.u, wbegin) * kRadToDeg;
  }
  rms_e /= static_cast<double>(runs.size());
  rms_u /= static_cast<double>(runs.size());

  // Describing functions at the forcing frequencies (the identifier's
  // estimator, as `cybercue frf`), for the figures.
  a.frf = ident::EstimateFrf(a.data, task.target.omega, task.disturbance.omega);

  const auto& p = a.result.params;
  const auto& res = a.result;
  UnitSummary& s = a.summary;
  s.subject = u.subject;
  s.condition = u.condition.name;
  s.model = ident::ToString(res.model);
  s.runs = static_cast<int>(runs.size());
  s.values = {p.K_v,
              p.T_L,
              p.tau_v,
              motion ? p.K_m : kNaN,
              motion ? p.tau_m : kNaN,
              p.omega_nm,
              p.zeta_nm,
              res.vaf.total,
              res.vaf.visual,
              motion ? res.vaf.motion : kNaN,
              motion ? res.vaf.visual_partial : kNaN,
              motion ? res.vaf.motion_partial : kNaN,
              rms_e,
              rms_u};
  s.true_vaf_single_run = kNaN;
  if (res.structure && res.model_source != "built-in")
    for (size_t i = 0; i < res.structure->model.params.size(); ++i)
      s.model_params.emplace_back(res.structure->model.params[i].name, res.structure->values[i]);
  s.fit = res.quality;
  s.flags = QualityFlags(s.fit);
  return a;
}

std::vector<std::string> QualityFlags(const ident::Quality& q) {
  std::vector<std::string> f;
  for (const auto& p : q.at_bound) f.push_back("at_bound:" + p);
  for (const auto& p : q.near_bound) f.push_back("near_bound:" + p);
  for (const auto& p : q.nonfinite_se) f.push_back("nonfinite_se:" + p);
  if (q.low_vaf) f.push_back("low_vaf");
  return f;
}

io::RunData ReadRunFile(const UnitSetup& setup, const std::string& path) {
  if (fs::path(path).extension() == ".lcm") {
    if (!setup.read_host_log)
      throw InputError(path + ": an LCM host log, and no host-log reader was given (ExperimentOptions::read_host_log)");
    return setup.read_host_log(path);
  }
  return io::ReadRunCsv(path);
}

UnitSummary RunUnit(const UnitSetup& setup, const Unit& u, const std::string& dir_name, const WorkCallback& work,
                    std::vector<std::string>* run_files, std::vector<uint64_t>* seeds) {
  const auto t0 = Clock::now();
  const fs::path dir(dir_name);
  fs::create_directories(dir);
  auto done = [&](double w) {
    if (work) work(w);
  };

  // 1. Runs: simulate (and write, in the simulate command's format) or read.
  std::vector<std::string> files;
  std::vector<double> true_vaf;
  seeds->clear();
  if (u.pilot) {
    io::WriteTextFile(
        (dir / "pilot.yaml").string(),
        u.pilot_model ? StructuredPilotYaml(*u.pilot_model, u.pilot_values, u.pilot->remnant) : PilotYaml(*u.pilot));
    for (int r = 1; r <= setup.repetitions; ++r) {
      const Repetition rep = SimulateRepetition(setup, u, r);
      const std::string f = (dir / ("rep" + std::to_string(r) + ".csv")).string();
      io::WriteRunCsv(f, rep.rows);
      files.push_back(f);
      seeds->push_back(rep.seed);
      true_vaf.push_back(rep.true_vaf);
      done(1);
    }
  } else {
    files = u.files;
  }
  // Both paths identify what the files hold, so simulated and recorded runs
  // of the same plan give the same summary.
  std::vector<io::RunData> runs;
  for (const auto& f : files) {
    runs.push_back(ReadRunFile(setup, f));
    runs.back().table = {};  // every column is in the vectors already
    if (!u.pilot) done(1);
  }

  // 2. Check, average, identify.
  const UnitAnalysis a = AnalyzeUnit(setup, u, runs);
  const bool motion = a.result.model == ident::ModelKind::kMultimodal;
  io::WriteRunCsv((dir / "average.csv").string(), task::ToRunRows(a.average));
  ident::WriteResultJson((dir / "ident.json").string(), a.result);
  done(kIdentifyWeight);
  // 3. The describing functions and the fitted model's curves, for the figures.
  // A pilot-model structure's curves are its own channels' (--model with a file).
  if (a.result.structure) {
    const auto& st = *a.result.structure;
    io::WriteTextFile((dir / "frf.csv").string(), ident::FrfCsv(a.frf, st.model, st.values));
    io::WriteTextFile((dir / "model_bode.csv").string(), ModelBodeCsv(st.model, st.values));
  } else {
    io::WriteTextFile((dir / "frf.csv").string(), ident::FrfCsv(a.frf, &a.result.params, motion));
    io::WriteTextFile((dir / "model_bode.csv").string(), ModelBodeCsv(a.result.params, motion));
  }

  UnitSummary s = a.summary;
  double tv = 0;
  for (double v : true_vaf) tv += v;
  s.true_vaf_single_run = true_vaf.empty() ? kNaN : tv / static_cast<double>(true_vaf.size());
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  run_files->clear();
  for (const auto& f : files) run_files->push_back(u.pilot ? fs::path(f).filename().string() : f);
  return s;
}

}  // namespace cybercue::experiment
