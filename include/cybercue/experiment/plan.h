#pragma once
// An experiment plan (cybercue experiment --plan PLAN.yaml), see
// docs/experiment.md. Strict YAML; its keys, types, defaults, ranges and
// meanings are declared once, in PlanSchema() (docs/experiment.md's key table
// is generated from it and checked by a test): the conditions (names, or maps
// that also set the controlled element, forcing and display; ConditionSettings
// below), repetitions, the master seed, and exactly one of `subjects`
// (simulated: a pilot per subject and condition, a pilot file's keys or a
// pilot-model file's) and `data` (recorded: DIR/<subject>/<condition>/*.csv),
// and `washouts` (chain files flown in place of a condition's Eq. (1) chain,
// simulated subjects only). With data, repetitions is optional; when given,
// every folder must hold exactly that many runs. Everything is checked here,
// before any work: unknown keys, unknown conditions, a subject missing a
// condition or having an extra one, empty or missing folders, an unpaired mix
// of run CSVs and LCM logs. Errors are one line:
// <file>:<line>: key '<path>': <problem>.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cybercue/config/task_config.h"
#include "cybercue/io/schema.h"
#include "cybercue/pilot/model_structure.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/washout/roll_washout.h"

namespace cybercue::experiment {

// What a condition given as a map changes besides the washout: its
// controlled element, forcing and display (the `conditions[]` keys of
// PlanSchema()).
struct ConditionSettings {
  task::TaskParams task;      // the config's task with the condition's element and forcing
  double display_gain = 1.0;  // -, displayed error per tracking error
  bool controlled_element = false, forcing = false, display = false;  // given in the plan
  // The element as a transfer function, e.g. "2 / s", "1 / (0.01 s + 1)", for the report.
  std::string ElementText() const;
  // A canonical text of what the plan set (empty when nothing but the washout):
  // part of the unit's cache hash.
  std::string Describe() const;
};

// One subject in one condition: the unit of work (runs, average, identify).
struct Unit {
  std::string subject;
  washout::Condition condition;
  // The condition's settings when the plan gives it as a map; null: the
  // experiment config's task as it is (a condition given by name).
  std::shared_ptr<const ConditionSettings> settings;
  std::optional<pilot::PilotParams> pilot;  // simulated subjects
  // A simulated subject of a pilot-model file: its structure and values (the
  // structure's order); `pilot` then holds them by role (ident::SeedFromValues)
  // and the remnant. Null: the seed's Fig. 4 pilot `pilot`.
  std::shared_ptr<const pilot::ModelStructure> pilot_model;
  std::vector<double> pilot_values;
  std::vector<std::string> files;  // recorded runs, sorted by name
  std::string washout_file;        // the plan's washouts entry ("" = Eq. (1))
};

struct Plan {
  std::string file;
  std::vector<washout::Condition> conditions;  // plan order
  int repetitions = 0;                         // 0: recorded, not fixed
  uint64_t seed = 1;
  std::vector<std::string> subjects;  // plan (or folder name) order
  bool recorded = false;
  std::string data_dir;                         // resolved, recorded only
  std::map<std::string, std::string> washouts;  // condition -> chain file (resolved)
  // condition -> its settings, for the conditions the plan gives as maps
  std::map<std::string, std::shared_ptr<const ConditionSettings>> settings;
  std::vector<Unit> units;  // subject-major, condition order
};

// Loads and validates a plan against an experiment config (for the
// conditions). Throws InputError.
Plan LoadPlan(const std::string& file, const config::TaskConfig& cfg);

// Every key of a plan file: what LoadPlan reads and docs/experiment.md lists.
// Its typed fields land in the Plan, or in the ConditionSettings of a
// condition given as a map (`conditions[].display.gain`).
const io::Schema<Plan, ConditionSettings>& PlanSchema();

// Per-run remnant seed and per-unit identifier seed, derived from the master
// seed: a 64-bit FNV-1a hash of "<seed>/<subject>/<condition>/<rep>" mixed by
// splitmix64. Independent of --jobs and of the order units run in.
uint64_t RunSeed(uint64_t master, const std::string& subject, const std::string& condition, int repetition);
uint64_t IdentifySeed(uint64_t master, const std::string& subject, const std::string& condition);

// 64-bit FNV-1a, for seeds and the staleness hash of a unit's inputs.
uint64_t Fnv1a(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ull);
inline uint64_t Fnv1a(const std::string& s, uint64_t h = 0xcbf29ce484222325ull) { return Fnv1a(s.data(), s.size(), h); }

}  // namespace cybercue::experiment
