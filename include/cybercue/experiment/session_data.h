#pragma once
// Recorded data that `cybercue session` wrote: DIR/<subject>/session.json
// (the manifest, docs/session.md) beside the subject's condition folders.
// The experiment binds its analysis to the manifests (docs/experiment.md,
// "Session data"):
//   * the experiment config is the one the session was flown with (a
//     --config whose bytes hash differently is refused);
//   * an incomplete session is refused unless allowed;
//   * every condition folder holds exactly the measurement runs the manifest
//     lists (a missing or an extra run file is named).
// The experiment library does not read manifests itself (it does not depend
// on the session area): the caller reads them (the `cybercue experiment`
// command with session::ReadManifest) and hands over what is checked here
// through ExperimentOptions::read_session, as it hands over .lcm host logs.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace cybercue::experiment {

// The manifest's file name inside a subject's folder.
inline constexpr const char* kSessionManifest = "session.json";

// The session's flags of a unit (SessionRecord::flags): a measurement run
// flown with a stick that was not a cockpit's device, and training that
// ended at max_runs without the asymptote rule holding.
inline constexpr const char* kFlagSyntheticStick = "synthetic_stick";
inline constexpr const char* kFlagTrainingWithoutAsymptote = "training_without_asymptote";

// One completed measurement run of a manifest.
struct SessionRun {
  std::string condition;
  int index = 0;                   // 1-based within the condition's measurement block
  std::vector<std::string> files;  // relative to the subject folder (run CSV, host log)
};

// What the experiment needs of one subject's manifest.
struct SessionRecord {
  std::string manifest;                 // path, for messages
  std::string mode;                     // "human" | "pilot"
  bool complete = false;                // the session flew its whole protocol
  bool in_progress = false;             // a run was being flown when the manifest was last written
  std::string config_file;              // the experiment config it was flown with, as recorded
  std::string config_hash;              // "fnv1a64:<16 hex digits>" of that file's bytes
  std::vector<SessionRun> measurement;  // completed measurement runs, in the order flown
  // Quality flags the session recorded for a condition's data
  // (kFlagSyntheticStick, kFlagTrainingWithoutAsymptote); empty when the
  // manifest records none.
  std::map<std::string, std::vector<std::string>> flags;  // condition -> flags
};

// Reads the manifest of a subject folder; nothing when the folder has none.
// Throws InputError for a manifest that cannot be read.
using SessionReader = std::function<std::optional<SessionRecord>(const std::string& subject_dir)>;

// "fnv1a64:<16 hex digits>" of a file's bytes (the manifest's input hash);
// InputError if it cannot be read.
std::string HashFileFnv1a64(const std::string& file);

// The result of checking a data folder against its manifests.
struct SessionCheck {
  int sessions = 0;                // subjects with a manifest
  std::string config_file;         // the experiment config to use ("" when no subject has a manifest)
  std::vector<std::string> notes;  // for the report (incomplete sessions allowed, subjects without one)
  // (subject, condition) -> the session's flags for that unit.
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> flags;
};

// Checks data_dir/<subject>/ against each subject's manifest (read), before
// the plan is loaded: one config for every manifest, and it must be
// config_file when that is given (the bytes' hash); a manifest that is not
// complete (or has a run in progress) is refused unless allow_incomplete;
// each condition folder's run files (*.csv, *.lcm; subfolders not looked
// into) must be exactly the files of the manifest's measurement runs.
// Subjects without a manifest are left to the plan's rules (noted). Throws
// InputError, one line naming the manifest and every missing or extra file.
SessionCheck CheckSessions(const std::string& data_dir, const SessionReader& read, const std::string& config_file,
                           bool allow_incomplete);

// The `data` folder of a plan file, resolved against the plan's folder; ""
// when the plan has none or cannot be parsed (LoadPlan then says why).
std::string PlanDataDir(const std::string& plan_file);

}  // namespace cybercue::experiment
