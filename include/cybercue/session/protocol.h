#pragma once
// An experiment protocol for `cybercue session` (docs/session.md): which
// conditions a subject flies, in which order, how many training and
// measurement runs, how long each run and break lasts. Strict YAML; its keys,
// types, defaults, ranges and meanings are declared once, in ProtocolSchema()
// (docs/session.md's key table is generated from it and checked by a test).
// Beyond each key's own range, LoadProtocol checks: each condition resolves in
// the task file (and the platform loads), `order` is a permutation of
// `conditions`, min_runs <= max_runs, the asymptote's `last` can apply, the
// stick profile loads, and every run can be identified (WhyNotAnalysable).
// Relative paths are relative to the protocol file. Every error is one line,
// <file>:<line>: key '<path>': <problem>, thrown as InputError before anything
// is written.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/io/schema.h"

namespace cybercue::session {

struct TrainingRule {
  int min_runs = 0;
  int max_runs = 0;
  int last = 0;           // scores the asymptote rule looks at
  double change_pct = 0;  // % spread allowed among them
};

struct Protocol {
  std::string file;
  std::vector<std::string> conditions;  // as listed
  std::vector<std::string> order;       // empty: Latin square
  std::optional<int> subject_index;
  TrainingRule training;
  int measurement_runs = 0;
  double run_length_s = 0;    // s
  double break_s = 0;         // s
  double countdown_s = 5;     // s
  double score_s = 5;         // s
  std::string stick_profile;  // resolved path; "" when not given
  std::string config;         // resolved path; "" = the shipped config
  std::string platform;       // resolved path; "" = the config's platform
  uint64_t seed = 1;
  bool blind = false;
};

struct ProtocolOptions {
  bool pilot = false;    // --pilot given: stick_profile not needed
  std::string config;    // --config: overrides the protocol's `config`
  std::string platform;  // --platform: overrides the protocol's `platform`
};

// Loads and checks a protocol: keys, ranges, that each condition resolves in
// the experiment config (and the platform loads), that the order is a
// permutation, that every run can be identified (WhyNotAnalysable).
Protocol LoadProtocol(const std::string& file, const ProtocolOptions& o);

// Every key of a protocol file: what LoadProtocol reads and docs/session.md lists.
const io::Schema<Protocol>& ProtocolSchema();

// One experiment config's window as `experiment` applies it to a run.
struct AnalysisWindow {
  double run_length_s = 0;    // s
  double dt = 0;              // s
  double duration_s = 0;      // the config's run (duration_s)
  double window_s = 0;        // the config's measurement_window_s
  std::vector<double> omega;  // rad/s, target and disturbance sines
  int min_window_samples = 0;
  std::string config_file;  // named in the reason
};

// Why runs of run_length_s flown with this experiment config could not be
// identified by `experiment`, or "" when they can. The experiment takes the
// window from t = duration_s - measurement_window_s to the run's end, so the
// run must:
//   - be at least duration_s long (`identify --config` refuses a shorter run);
//   - leave at least min_window_samples samples in that window (the
//     identifier's minimum, ident::Options::min_window_samples);
//   - give that window whole periods of every target and disturbance sine
//     (to 1e-3 of a period, the FRF's rule): otherwise their Fourier
//     coefficients leak.
std::string WhyNotAnalysable(const AnalysisWindow& w);

}  // namespace cybercue::session
