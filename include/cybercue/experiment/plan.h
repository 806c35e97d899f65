#pragma once
// An experiment plan (cybercue experiment --plan PLAN.yaml), see
// docs/experiment.md. YAML with exactly these top-level keys:
//   conditions:  [names]       condition names of the experiment config (or
//                              k<K>-w<omega>), in the order of the figures
//   repetitions: N             runs per subject and condition (>= 1)
//   seed:        S             master seed (unsigned 64-bit), default 1
//   subjects:    {S1: {<condition>: <pilot>, ...}, ...}   simulated subjects;
//                <pilot> has exactly the keys of a pilot file (K_v, T_L,
//                tau_v, K_m, tau_m, omega_nm, zeta_nm, remnant: {K_n, T_n})
//   data:        DIR           instead of subjects: recorded runs as
//                              DIR/<subject>/<condition>/*.csv (relative to
//                              the plan file unless absolute)
//   washouts:    {<condition>: FILE}   optional, simulated subjects only: a
//                              washout chain file (config/washout/ format,
//                              relative to the plan file unless absolute)
//                              flown in that condition in place of its
//                              Eq. (1) chain, as `simulate --washout FILE`;
//                              the condition keeps its name (and its K, omega
//                              for the criterion figures)
// Exactly one of subjects and data. With data, repetitions is optional; when
// given, every folder must hold exactly that many runs. Everything is checked
// here, before any work: unknown keys, unknown conditions, a subject missing a
// condition or having an extra one, empty or missing folders, LCM logs (not
// readable yet). Errors are one line: <file>:<line>: key '<path>': <problem>.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/config/task_config.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::experiment {

// One subject in one condition: the unit of work (runs, average, identify).
struct Unit {
  std::string subject;
  washout::Condition condition;
  std::optional<pilot::PilotParams> pilot;  // simulated subjects
  std::vector<std::string> files;           // recorded runs, sorted by name
  std::string washout_file;                 // the plan's washouts entry ("" = Eq. (1))
};

struct Plan {
  std::string file;
  std::vector<washout::Condition> conditions;  // plan order
  int repetitions = 0;                         // 0: recorded, not fixed
  uint64_t seed = 1;
  std::vector<std::string> subjects;           // plan (or folder name) order
  bool recorded = false;
  std::string data_dir;                        // resolved, recorded only
  std::map<std::string, std::string> washouts; // condition -> chain file (resolved)
  std::vector<Unit> units;                     // subject-major, condition order
};

// Loads and validates a plan against an experiment config (for the
// conditions). Throws InputError.
Plan LoadPlan(const std::string& file, const config::TaskConfig& cfg);

// Per-run remnant seed and per-unit identifier seed, derived from the master
// seed: a 64-bit FNV-1a hash of "<seed>/<subject>/<condition>/<rep>" mixed by
// splitmix64. Independent of --jobs and of the order units run in.
uint64_t RunSeed(uint64_t master, const std::string& subject, const std::string& condition,
                 int repetition);
uint64_t IdentifySeed(uint64_t master, const std::string& subject, const std::string& condition);

// 64-bit FNV-1a, for seeds and the staleness hash of a unit's inputs.
uint64_t Fnv1a(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ull);
inline uint64_t Fnv1a(const std::string& s, uint64_t h = 0xcbf29ce484222325ull) {
  return Fnv1a(s.data(), s.size(), h);
}

}  // namespace cybercue::experiment
