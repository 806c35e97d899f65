#pragma once
// The session manifest, DIR/<subject>/session.json: the record of one
// subject's session that resuming trusts (docs/session.md lists the fields).
// Rewritten atomically (io::WriteTextFile) before and after every run, so a
// kill at any moment leaves either the old or the new manifest. Times are UTC
// ISO 8601 with milliseconds; scores are RMS e over the run, degrees; file
// paths are relative to the subject's folder.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cybercue::session {

inline constexpr const char* kTraining = "training";
inline constexpr const char* kMeasurement = "measurement";

// Where a run's stick came from (human sessions), from the stick_info_t the
// publisher sent (msg/stick_info_t.lcm) and the samples the session saw
// during the run.
struct StickProvenance {
  std::string source;        // "device" | "synthetic" | "unknown" | "none" | "simulated_pilot"
  int64_t publisher_id = 0;  // stick_t publisher_id the run's samples came from (most of them)
  int64_t session_nonce = 0;
  std::string publisher;  // "cybercue cockpit 0.1.0"
  std::string device_name, device_guid;
  std::string profile_file, profile_hash;        // the cockpit's profile and its fnv1a64 hash
  std::optional<bool> profile_matches_protocol;  // its hash == the protocol's stick_profile's
  int64_t samples = 0;                           // valid samples of that publisher the session saw during the run
  int64_t synthetic_samples = 0;                 // of them, flagged stick_t FLAG_SYNTHETIC
  int other_publishers = 0;                      // further publisher ids seen during the run
};

struct RunRecord {
  std::string condition;
  std::string kind;  // kTraining | kMeasurement
  int index = 0;     // 1-based within the condition's training or measurement block
  // deg, RMS of e over the WHOLE run (every tick flown), the number shown to
  // the pilot; written as both "score" and "score_rms_e_run". Not the
  // report's rms_e, which covers the measurement window only.
  double score = 0;
  std::string start_utc, end_utc;
  std::optional<uint64_t> seed;  // remnant seed (simulated pilot only)
  bool platform_on = false;
  std::vector<std::string> files;        // relative to the subject folder
  std::optional<StickProvenance> stick;  // unset in manifests written before it was recorded
  // Human session, and the run's stick was not verified as a cockpit's
  // device (generated, unidentified or absent): never a subject's data.
  bool synthetic_stick = false;
};

struct AbortRecord {
  RunRecord run;       // score unset (NaN) unless the run got one
  std::string reason;  // "operator abort" | "interrupted" | "fault" | "files missing"
  std::string detail;  // e.g. the signal or fault name
  int64_t ticks = -1;  // run ticks flown before the abort; -1 unknown
};

// How a condition's training ended (derived from runs and the protocol's
// rule each time the manifest is written; only for conditions whose training
// is done).
struct TrainingEnd {
  std::string condition;
  int runs = 0;                    // training runs completed
  bool asymptote_reached = false;  // the rule held over the last `last` scores
  double spread_pct = 0;           // the rule's number; NaN when undefined
  // Training stopped at max_runs without the rule holding: the subject may
  // not have levelled off.
  bool max_runs_without_asymptote = false;
};

struct InputHash {
  std::string role;  // protocol, config, platform, pilot, stick_profile
  std::string file;  // as used (absolute or as given)
  std::string hash;  // "fnv1a64:<16 hex digits>" of the file's bytes
};

struct Manifest {
  int format = 1;
  std::string cybercue_version;
  std::string subject;
  int subject_index = 0;
  std::string order_source;  // "latin_square" | "protocol"
  std::vector<std::string> order;
  std::string mode;  // "human" | "pilot"
  uint64_t seed = 1;
  std::vector<InputHash> inputs;
  std::vector<RunRecord> runs;           // completed runs, in the order flown
  std::vector<AbortRecord> aborted;      // aborted and interrupted runs
  std::optional<RunRecord> in_progress;  // written before a run starts
  bool blind = false;                    // the protocol's blind
  bool allow_synthetic_stick = false;    // --allow-synthetic-stick (last start or resume)
  std::vector<TrainingEnd> training;     // by condition, in order
  bool complete = false;
  std::string created_utc, updated_utc;
};

std::string ManifestJson(const Manifest& m);
// Reads a manifest written by ManifestJson; InputError naming the file and
// field otherwise.
Manifest ReadManifest(const std::string& file);
void WriteManifest(const std::string& file, const Manifest& m);  // atomic

// "fnv1a64:<hex>" of the bytes of `file`; InputError if it cannot be read.
std::string HashFile(const std::string& file);
// 64-bit FNV-1a (the same function as experiment::Fnv1a).
uint64_t Fnv1a64(const std::string& bytes, uint64_t h = 0xcbf29ce484222325ull);
// The simulated pilot's remnant seed for one run: splitmix64(FNV-1a-64(
// "<master>/<subject>/<condition>/<kind>/<index>")), i.e.
// experiment::RunSeed(master, subject, condition + "/" + kind, index).
// The same run always gets the same seed, so a run redone after an abort
// flies exactly what the uninterrupted session would have.
uint64_t SessionRunSeed(uint64_t master, const std::string& subject, const std::string& condition,
                        const std::string& kind, int index);

// Now as UTC ISO 8601 with milliseconds, e.g. 2026-12-16T06:31:39.123Z.
std::string UtcNow();

// The cybercue version (CMake's project version).
std::string Version();

}  // namespace cybercue::session
