#pragma once
// An experiment protocol for `cybercue session` (docs/session.md): which
// conditions a subject flies, in which order, how many training and
// measurement runs, how long each run and break lasts. Strict YAML with these
// keys (issue 9's, then cybercue's own):
//   conditions:       [names]   experiment-config names or k<K>-w<omega>; >= 1, unique
//   order:            [names]   optional: a permutation of conditions (every subject
//                               flies it); default: the Williams Latin-square row
//                               of the subject's index
//   subject_index:    N         optional (>= 0): picks the Latin-square row; default:
//                               the subject's index in the data folder
//   training:         {min_runs: N, max_runs: M, asymptote: {last: L, change_pct: X}}
//                               per condition min..max runs (1 <= N <= M, M >= 1);
//                               training stops early, after at least N runs, once
//                               the last L scores (2 <= L, L <= M if N < M) spread by less
//                               than X % of their mean (asymptote.h)
//   measurement_runs: N         >= 1 (the seed: 5)
//   run_length_s:     T         s of tracking per run; at least the experiment's
//                               measurement window, a whole number of ticks
//   break_s:          T         s of rest after each run's score (>= 0)
//   stick_profile:    FILE      the cockpit's stick profile (checked with
//                               stick::LoadStickProfile, hashed into the
//                               manifest); required unless --pilot
//   countdown_s:      T         s of countdown before each run (default 5)
//   score_s:          T         s the score is shown before the break (default 5)
//   config:           FILE      experiment config (default: shipped roll-tracking.yaml)
//   platform:         FILE      platform file (default: the config's)
//   seed:             S         master seed of the simulated pilot's remnant (default 1)
// Relative paths are relative to the protocol file. Every error is one line,
// <file>:<line>: key '<path>': <problem>, thrown as InputError before anything
// is written.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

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
  double run_length_s = 0;  // s
  double break_s = 0;       // s
  double countdown_s = 5;   // s
  double score_s = 5;       // s
  std::string stick_profile;  // resolved path; "" when not given
  std::string config;         // resolved path; "" = the shipped config
  std::string platform;       // resolved path; "" = the config's platform
  uint64_t seed = 1;
};

struct ProtocolOptions {
  bool pilot = false;       // --pilot given: stick_profile not needed
  std::string config;       // --config: overrides the protocol's `config`
  std::string platform;     // --platform: overrides the protocol's `platform`
};

// Loads and checks a protocol: keys, ranges, that each condition resolves in
// the experiment config (and the platform loads), that the order is a
// permutation, that run_length_s covers the measurement window.
Protocol LoadProtocol(const std::string& file, const ProtocolOptions& o);

}  // namespace cybercue::session
