// cybercue identify: fit the multimodal pilot model to recorded runs.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/exchange/import.h"
#include "ident_inputs.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/ident/runs.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::app {
namespace {

struct IdentifyOptions {
  IdentInputs ident;  // --model, --window-start, --initial-state, --noise-ar (shared with experiment)
  std::string config;
  std::string out;
  std::string frf;
  std::string mapping;  // .mat/HDF5 runs by a mapping file
  uint64_t seed = 1;
  bool one_washout = false;  // --one-washout
  std::vector<std::string> runs;
};

int RunIdentify(const IdentifyOptions& a) {
  ident::Options o = a.ident.Apply({});
  // The experiment config gives the run's length and the window.
  const config::TaskConfig cfg = config::LoadTaskConfig(a.config.empty() ? config::DefaultTaskFile() : a.config);
  if (!o.window_start_explicit) o.window_start = cfg.task.duration - cfg.task.window;
  o.run_ticks = static_cast<long>(cfg.task.ticks());
  ident::ApplyTaskForcing(&o, cfg.task);
  o.seed = a.seed;
  o.check_same_washout = !a.one_washout;
  const std::vector<io::RunData> runs = exchange::ReadRuns(a.runs, a.mapping);  // CSVs, or by --mapping
  // A run that holds just the window (or starts mid-flight, cut from a longer
  // one) is identified over its last measurement_window_s.
  const bool window_given = o.window_start_explicit;
  ident::ApplyRecordWindow(&o, ident::ToRunSignals(runs), cfg.task);
  const ident::Data data = ident::PrepareData(ident::ToRunSignals(runs), o);
  // Describing functions at the config's forcing table, over the window the
  // fit uses; estimated first, so a refused window leaves no output at all.
  std::vector<ident::FrfPoint> frf;
  if (!a.frf.empty())
    frf = ident::EstimateFrf(data, cfg.task.target.omega, cfg.task.disturbance.omega,
                             window_given              ? ident::WindowStartFlag(o.window_start)
                             : o.window_start_explicit ? "measurement_window_s (the run's last " +
                                                             std::to_string(cfg.task.window_ticks()) + " samples)"
                                                       : "duration_s - measurement_window_s");
  const ident::Result r = ident::Identify(data, o);
  for (const auto& n : r.notes) std::fprintf(stderr, "cybercue identify: note: %s\n", n.c_str());
  std::fputs(ident::FormatTable(r).c_str(), stdout);
  if (!a.frf.empty())
    io::WriteTextFile(a.frf, r.structure ? ident::FrfCsv(frf, r.structure->model, r.structure->values)
                                         : ident::FrfCsv(frf, &r.params, r.model == ident::ModelKind::kMultimodal));
  if (!a.out.empty()) ident::WriteResultJson(a.out, r);
  return 0;
}

Registrar identify_command{
    "identify", "Identify the multimodal pilot model (maximum likelihood, NLopt) from run CSVs",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<IdentifyOptions>();
      o->ident.AddOptions(sub, false);
      sub.add_option("--config", o->config,
                     "Task file giving the run length, window and forcing (default: "
                     "shipped config/roll-tracking.yaml)");
      sub.add_option("--out", o->out, "Result JSON");
      sub.add_option("--seed", o->seed, "Seed of the global search (default 1)");
      sub.add_option("--frf", o->frf, "Also write describing-function estimates beside the fitted model (CSV)");
      sub.add_option("--mapping", o->mapping,
                     "Read the runs from .mat/HDF5 files by this mapping file (docs/data-exchange.md)");
      sub.add_flag("--one-washout", o->one_washout,
                   "The runs were flown with one washout chain that Eq. (1) does not describe (a type: mpc "
                   "chain): average them without the Eq. (1) consistency check (the fits are still reported)");
      sub.add_option("runs", o->runs, "Run CSVs of one condition (averaged sample by sample)")->required();
      return [o] { return RunIdentify(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
