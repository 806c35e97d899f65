// cybercue frf: describing-function estimates of Hpv and Hpm at the forcing
// frequencies (van Paassen & Mulder 1998), as CSV.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/exchange/import.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/ident/runs.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::app {
namespace {

struct FrfArgs {
  std::optional<double> window_start;  // s; none: the run's last measurement window
  std::string config;
  std::string mapping;
  std::string pilot;
  std::string out;
  std::vector<std::string> runs;
};

int RunFrf(const FrfArgs& a) {
  // The forcing table is the experiment config's, always (the shipped one
  // unless --config): frequencies found in the data would be the window's
  // DFT bins, not the forcing's, whenever the window is not whole periods.
  const config::TaskConfig cfg = config::LoadTaskConfig(a.config.empty() ? config::DefaultTaskFile() : a.config);
  // Run CSVs, or .mat/HDF5 runs by --mapping (all of them averaged).
  const std::vector<io::RunData> runs = exchange::ReadRuns(a.runs, a.mapping);
  const auto pts = ident::TaskFrf(ident::ToRunSignals(runs), cfg.task, a.window_start);
  std::string text;
  if (!a.pilot.empty()) {
    // The one strict reader of identifier results (ident/result_io.h).
    const ident::ResultFile rf = ident::LoadResultFile(a.pilot);
    const auto p = rf.params;
    // A pilot-model structure's result overlays that structure's channels.
    text = rf.structure ? ident::FrfCsv(pts, *rf.structure, rf.values) : ident::FrfCsv(pts, &p, p.K_m != 0.0);
  } else {
    text = ident::FrfCsv(pts);
  }
  if (a.out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    io::WriteTextFile(a.out, text);
  }
  return 0;
}

Registrar frf_command{
    "frf", "Describing-function estimates of Hpv and Hpm at the forcing frequencies (CSV)",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<FrfArgs>();
      auto ws = std::make_shared<double>(0.0);
      auto* ws_opt = sub.add_option("--window-start", *ws,
                                    "Start of the measurement window, s (default: the run's last "
                                    "measurement_window_s, 8.08 s in a 90 s run); the window must "
                                    "span whole forcing periods (81.92 s)");
      sub.add_option("--config", o->config,
                     "Task file giving the forcing frequencies and the window (default: "
                     "shipped config/roll-tracking.yaml)");
      sub.add_option("--mapping", o->mapping,
                     "Read the runs from .mat/HDF5 files by this mapping file (docs/data-exchange.md)");
      sub.add_option(
          "--pilot", o->pilot,
          "identify result JSON: add the model's Hpv, Hpm columns (a pilot-model file's result: its error and motion "
          "channels)");
      sub.add_option("--out", o->out, "Output CSV (default: stdout)");
      sub.add_option("runs", o->runs, "Run CSVs of one condition (averaged); with --mapping, data files")->required();
      return [o, ws, ws_opt] {
        if (ws_opt->count() > 0) o->window_start = *ws;
        return RunFrf(*o);
      };
    }};

}  // namespace
}  // namespace cybercue::app
