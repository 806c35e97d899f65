// cybercue frf: describing-function estimates of Hpv and Hpm at the forcing
// frequencies (van Paassen & Mulder 1998), as CSV.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/ident/runs.h"
#include "cybercue/io/csv.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::app {
namespace {

struct FrfOptions {
  double window_start = 8.08;
  std::string config;
  std::string pilot;
  std::string out;
  std::vector<std::string> runs;
};

int RunFrf(const FrfOptions& a) {
  ident::Options o;
  o.window_start = a.window_start;
  o.min_window_samples = 64;
  std::vector<io::RunData> runs;
  for (const auto& f : a.runs) runs.push_back(io::ReadRunCsv(f));
  const ident::Data data = ident::PrepareData(ident::ToRunSignals(runs), o);
  std::vector<double> wt, wd;
  if (!a.config.empty()) {
    const auto cfg = config::LoadTaskConfig(a.config);
    wt = cfg.task.target.omega;
    wd = cfg.task.disturbance.omega;
  }
  const auto pts = ident::EstimateFrf(data, wt, wd);
  std::string text;
  if (!a.pilot.empty()) {
    // The one strict reader of identifier results (ident/result_io.h).
    const auto p = ident::LoadResultFile(a.pilot).params;
    text = ident::FrfCsv(pts, &p, p.K_m != 0.0);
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

Registrar reg{"frf",
              "Describing-function estimates of Hpv and Hpm at the forcing frequencies (CSV)",
              [](CLI::App& sub) -> Action {
                auto o = std::make_shared<FrfOptions>();
                sub.add_option("--window-start", o->window_start, "Start of the measurement window, s (default 8.08)");
                sub.add_option("--config", o->config,
                               "Experiment file for the forcing frequencies (default: detected from ft, fd)");
                sub.add_option("--pilot", o->pilot, "identify result JSON: add the model's Hpv, Hpm columns");
                sub.add_option("--out", o->out, "Output CSV (default: stdout)");
                sub.add_option("runs", o->runs, "Run CSVs of one condition (averaged)")->required();
                return [o] { return RunFrf(*o); };
              }};

}  // namespace
}  // namespace cybercue::app
