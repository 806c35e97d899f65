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

struct RunRecord {
  std::string condition;
  std::string kind;   // kTraining | kMeasurement
  int index = 0;      // 1-based within the condition's training or measurement block
  double score = 0;   // deg RMS e (completed runs)
  std::string start_utc, end_utc;
  std::optional<uint64_t> seed;  // remnant seed (simulated pilot only)
  bool platform_on = false;
  std::vector<std::string> files;  // relative to the subject folder
};

struct AbortRecord {
  RunRecord run;         // score unset (NaN) unless the run got one
  std::string reason;    // "operator abort" | "interrupted" | "fault" | "files missing"
  std::string detail;    // e.g. the signal or fault name
  int64_t ticks = -1;    // run ticks flown before the abort; -1 unknown
};

struct InputHash {
  std::string role;   // protocol, config, platform, pilot, stick_profile
  std::string file;   // as used (absolute or as given)
  std::string hash;   // "fnv1a64:<16 hex digits>" of the file's bytes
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
  std::vector<RunRecord> runs;       // completed runs, in the order flown
  std::vector<AbortRecord> aborted;  // aborted and interrupted runs
  std::optional<RunRecord> in_progress;  // written before a run starts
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
