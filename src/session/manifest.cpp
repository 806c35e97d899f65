#include "cybercue/session/manifest.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/json.h"
#include "cybercue/io/number.h"
#include "cybercue/io/text.h"

#ifndef CYBERCUE_VERSION
// Keep equal to project(cybercue VERSION ...) in CMakeLists.txt and main.cpp's
// --version (tests/session/manifest_test.cpp compares with `cybercue --version`).
#define CYBERCUE_VERSION "0.1.0"
#endif

namespace cybercue::session {
namespace {

// JSON strings through the one writer (io/json.h).
std::string Quote(const std::string& s) { return io::JsonString(s); }

// int64 ids as 16 hex digits (io::Hex64).
std::string StickJson(const StickProvenance& p) {
  std::ostringstream o;
  o << "{\"source\": " << Quote(p.source) << ", \"publisher_id\": " << Quote(io::Hex64(p.publisher_id))
    << ", \"session_nonce\": " << Quote(io::Hex64(p.session_nonce)) << ", \"publisher\": " << Quote(p.publisher)
    << ", \"device_name\": " << Quote(p.device_name) << ", \"device_guid\": " << Quote(p.device_guid)
    << ", \"profile_file\": " << Quote(p.profile_file) << ", \"profile_hash\": " << Quote(p.profile_hash)
    << ", \"profile_matches_protocol\": "
    << (p.profile_matches_protocol ? (*p.profile_matches_protocol ? "true" : "false") : "null")
    << ", \"samples\": " << p.samples << ", \"synthetic_samples\": " << p.synthetic_samples
    << ", \"other_publishers\": " << p.other_publishers << "}";
  return o.str();
}

std::string RunJson(const RunRecord& r, const std::string& ind, bool with_score) {
  std::ostringstream o;
  o << "{\"condition\": " << Quote(r.condition) << ", \"kind\": " << Quote(r.kind) << ", \"index\": " << r.index;
  // "score" is kept for readers of the first manifests; "score_rms_e_run"
  // says what it is: RMS e over the whole run, not over the window.
  if (with_score)
    o << ", \"score\": " << io::JsonNumber(r.score) << ", \"score_rms_e_run\": " << io::JsonNumber(r.score);
  o << ",\n"
    << ind << " \"start_utc\": " << Quote(r.start_utc)
    << ", \"end_utc\": " << (r.end_utc.empty() ? "null" : Quote(r.end_utc))
    << ", \"seed\": " << (r.seed ? std::to_string(*r.seed) : "null")
    << ", \"platform_on\": " << (r.platform_on ? "true" : "false") << ",\n"
    << ind << " \"files\": [";
  for (size_t i = 0; i < r.files.size(); ++i) o << (i ? ", " : "") << Quote(r.files[i]);
  o << "],\n"
    << ind << " \"synthetic_stick\": " << (r.synthetic_stick ? "true" : "false")
    << ", \"stick\": " << (r.stick ? StickJson(*r.stick) : "null");
  return o.str();
}

[[noreturn]] void Bad(const std::string& file, const std::string& what) {
  throw InputError(file + ": " + what +
                   " (not a session manifest of this cybercue; move it away "
                   "to start the subject afresh)");
}

template <class T>
T Get(const YAML::Node& n, const char* key, const std::string& file, const std::string& where) {
  // A list element that is not an object ("inputs": [1]) used to escape as
  // YAML::BadSubscript (found by fuzz/session_manifest_fuzz.cpp).
  if (!n.IsMap()) Bad(file, where + "expected an object");
  const YAML::Node v = n[key];
  if (!v.IsDefined()) Bad(file, where + "missing field '" + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    Bad(file, where + "field '" + key + "' has the wrong type");
  }
}

int64_t ParseHex64(const std::string& s, const std::string& file, const std::string& where) {
  if (s.empty() || s.size() > 16 || s.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
    Bad(file, where + "expected up to 16 hex digits, got '" + s + "'");
  return static_cast<int64_t>(std::stoull(s, nullptr, 16));
}

RunRecord ParseRun(const YAML::Node& n, const std::string& file, const std::string& where) {
  if (!n.IsMap()) Bad(file, where + "expected an object");
  RunRecord r;
  r.condition = Get<std::string>(n, "condition", file, where);
  r.kind = Get<std::string>(n, "kind", file, where);
  if (r.kind != kTraining && r.kind != kMeasurement) Bad(file, where + "unknown kind '" + r.kind + "'");
  r.index = Get<int>(n, "index", file, where);
  const char* score_key = n["score_rms_e_run"].IsDefined() ? "score_rms_e_run" : "score";
  if (n[score_key].IsDefined() && !n[score_key].IsNull())
    r.score = Get<double>(n, score_key, file, where);
  else
    r.score = std::nan("");
  r.start_utc = Get<std::string>(n, "start_utc", file, where);
  if (n["end_utc"].IsDefined() && !n["end_utc"].IsNull()) r.end_utc = Get<std::string>(n, "end_utc", file, where);
  if (n["seed"].IsDefined() && !n["seed"].IsNull()) r.seed = Get<uint64_t>(n, "seed", file, where);
  r.platform_on = Get<bool>(n, "platform_on", file, where);
  r.files = Get<std::vector<std::string>>(n, "files", file, where);
  // Fields added later: optional, so earlier manifests still read.
  if (n["synthetic_stick"].IsDefined()) r.synthetic_stick = Get<bool>(n, "synthetic_stick", file, where);
  const YAML::Node st = n["stick"];
  if (st.IsDefined() && !st.IsNull()) {
    const std::string w = where + "stick: ";
    StickProvenance p;
    p.source = Get<std::string>(st, "source", file, w);
    p.publisher_id = ParseHex64(Get<std::string>(st, "publisher_id", file, w), file, w + "publisher_id: ");
    p.session_nonce = ParseHex64(Get<std::string>(st, "session_nonce", file, w), file, w + "session_nonce: ");
    p.publisher = Get<std::string>(st, "publisher", file, w);
    p.device_name = Get<std::string>(st, "device_name", file, w);
    p.device_guid = Get<std::string>(st, "device_guid", file, w);
    p.profile_file = Get<std::string>(st, "profile_file", file, w);
    p.profile_hash = Get<std::string>(st, "profile_hash", file, w);
    if (st["profile_matches_protocol"].IsDefined() && !st["profile_matches_protocol"].IsNull())
      p.profile_matches_protocol = Get<bool>(st, "profile_matches_protocol", file, w);
    p.samples = Get<int64_t>(st, "samples", file, w);
    p.synthetic_samples = Get<int64_t>(st, "synthetic_samples", file, w);
    p.other_publishers = Get<int>(st, "other_publishers", file, w);
    r.stick = p;
  }
  return r;
}

}  // namespace

std::string ManifestJson(const Manifest& m) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"format\": " << m.format << ",\n";
  o << "  \"cybercue_version\": " << Quote(m.cybercue_version) << ",\n";
  o << "  \"subject\": " << Quote(m.subject) << ",\n";
  o << "  \"subject_index\": " << m.subject_index << ",\n";
  o << "  \"order_source\": " << Quote(m.order_source) << ",\n";
  o << "  \"order\": [";
  for (size_t i = 0; i < m.order.size(); ++i) o << (i ? ", " : "") << Quote(m.order[i]);
  o << "],\n";
  o << "  \"mode\": " << Quote(m.mode) << ",\n";
  o << "  \"seed\": " << m.seed << ",\n";
  o << "  \"hash_algorithm\": \"fnv1a64\",\n";
  o << "  \"inputs\": [";
  for (size_t i = 0; i < m.inputs.size(); ++i)
    o << (i ? ",\n" : "\n") << "    {\"role\": " << Quote(m.inputs[i].role) << ", \"file\": " << Quote(m.inputs[i].file)
      << ", \"hash\": " << Quote(m.inputs[i].hash) << "}";
  o << (m.inputs.empty() ? "],\n" : "\n  ],\n");
  o << "  \"runs\": [";
  for (size_t i = 0; i < m.runs.size(); ++i)
    o << (i ? ",\n" : "\n") << "    " << RunJson(m.runs[i], "    ", true) << "}";
  o << (m.runs.empty() ? "],\n" : "\n  ],\n");
  o << "  \"aborted\": [";
  for (size_t i = 0; i < m.aborted.size(); ++i) {
    const auto& a = m.aborted[i];
    o << (i ? ",\n" : "\n") << "    " << RunJson(a.run, "    ", true) << ",\n"
      << "     \"reason\": " << Quote(a.reason) << ", \"detail\": " << Quote(a.detail) << ", \"ticks\": " << a.ticks
      << "}";
  }
  o << (m.aborted.empty() ? "],\n" : "\n  ],\n");
  o << "  \"blind\": " << (m.blind ? "true" : "false") << ",\n";
  o << "  \"allow_synthetic_stick\": " << (m.allow_synthetic_stick ? "true" : "false") << ",\n";
  o << "  \"training\": [";
  for (size_t i = 0; i < m.training.size(); ++i) {
    const auto& t = m.training[i];
    o << (i ? ",\n" : "\n") << "    {\"condition\": " << Quote(t.condition) << ", \"runs\": " << t.runs
      << ", \"asymptote_reached\": " << (t.asymptote_reached ? "true" : "false")
      << ", \"spread_pct\": " << io::JsonNumber(t.spread_pct)
      << ", \"max_runs_without_asymptote\": " << (t.max_runs_without_asymptote ? "true" : "false") << "}";
  }
  o << (m.training.empty() ? "],\n" : "\n  ],\n");
  o << "  \"in_progress\": " << (m.in_progress ? RunJson(*m.in_progress, "  ", false) + "}" : "null") << ",\n";
  o << "  \"complete\": " << (m.complete ? "true" : "false") << ",\n";
  o << "  \"created_utc\": " << Quote(m.created_utc) << ",\n";
  o << "  \"updated_utc\": " << Quote(m.updated_utc) << "\n";
  o << "}\n";
  return o.str();
}

Manifest ReadManifest(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);  // JSON is the flow subset of YAML 1.2
  } catch (const YAML::Exception& e) {
    Bad(file, "unreadable: " + std::string(e.what()));
  }
  if (!root.IsMap()) Bad(file, "expected a JSON object");
  Manifest m;
  m.format = Get<int>(root, "format", file, "");
  if (m.format != 1) Bad(file, "format " + std::to_string(m.format) + " is not 1");
  m.cybercue_version = Get<std::string>(root, "cybercue_version", file, "");
  m.subject = Get<std::string>(root, "subject", file, "");
  m.subject_index = Get<int>(root, "subject_index", file, "");
  m.order_source = Get<std::string>(root, "order_source", file, "");
  m.order = Get<std::vector<std::string>>(root, "order", file, "");
  m.mode = Get<std::string>(root, "mode", file, "");
  m.seed = Get<uint64_t>(root, "seed", file, "");
  const YAML::Node in = root["inputs"];
  if (!in.IsSequence()) Bad(file, "field 'inputs' is not a list");
  for (size_t i = 0; i < in.size(); ++i) {
    const std::string w = "inputs[" + std::to_string(i) + "]: ";
    m.inputs.push_back({Get<std::string>(in[i], "role", file, w), Get<std::string>(in[i], "file", file, w),
                        Get<std::string>(in[i], "hash", file, w)});
  }
  const YAML::Node runs = root["runs"];
  if (!runs.IsSequence()) Bad(file, "field 'runs' is not a list");
  for (size_t i = 0; i < runs.size(); ++i)
    m.runs.push_back(ParseRun(runs[i], file, "runs[" + std::to_string(i) + "]: "));
  const YAML::Node ab = root["aborted"];
  if (!ab.IsSequence()) Bad(file, "field 'aborted' is not a list");
  for (size_t i = 0; i < ab.size(); ++i) {
    const std::string w = "aborted[" + std::to_string(i) + "]: ";
    AbortRecord a;
    a.run = ParseRun(ab[i], file, w);
    a.reason = Get<std::string>(ab[i], "reason", file, w);
    a.detail = Get<std::string>(ab[i], "detail", file, w);
    a.ticks = Get<int64_t>(ab[i], "ticks", file, w);
    m.aborted.push_back(std::move(a));
  }
  const YAML::Node ip = root["in_progress"];
  if (ip.IsDefined() && !ip.IsNull()) m.in_progress = ParseRun(ip, file, "in_progress: ");
  if (root["blind"].IsDefined()) m.blind = Get<bool>(root, "blind", file, "");
  if (root["allow_synthetic_stick"].IsDefined())
    m.allow_synthetic_stick = Get<bool>(root, "allow_synthetic_stick", file, "");
  if (const YAML::Node tr = root["training"]; tr.IsDefined()) {
    if (!tr.IsSequence()) Bad(file, "field 'training' is not a list");
    for (size_t i = 0; i < tr.size(); ++i) {
      const std::string w = "training[" + std::to_string(i) + "]: ";
      TrainingEnd t;
      t.condition = Get<std::string>(tr[i], "condition", file, w);
      t.runs = Get<int>(tr[i], "runs", file, w);
      t.asymptote_reached = Get<bool>(tr[i], "asymptote_reached", file, w);
      t.spread_pct = tr[i]["spread_pct"].IsNull() ? std::nan("") : Get<double>(tr[i], "spread_pct", file, w);
      t.max_runs_without_asymptote = Get<bool>(tr[i], "max_runs_without_asymptote", file, w);
      m.training.push_back(std::move(t));
    }
  }
  m.complete = Get<bool>(root, "complete", file, "");
  m.created_utc = Get<std::string>(root, "created_utc", file, "");
  m.updated_utc = Get<std::string>(root, "updated_utc", file, "");
  return m;
}

void WriteManifest(const std::string& file, const Manifest& m) { io::WriteTextFile(file, ManifestJson(m)); }

uint64_t Fnv1a64(const std::string& bytes, uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string HashFile(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  if (!f) throw InputError(file + ": cannot be read (to hash it into the session manifest)");
  std::ostringstream ss;
  ss << f.rdbuf();
  char b[32];
  std::snprintf(b, sizeof b, "fnv1a64:%016llx", static_cast<unsigned long long>(Fnv1a64(ss.str())));
  return b;
}

uint64_t SessionRunSeed(uint64_t master, const std::string& subject, const std::string& condition,
                        const std::string& kind, int index) {
  uint64_t z =
      Fnv1a64(std::to_string(master) + "/" + subject + "/" + condition + "/" + kind + "/" + std::to_string(index));
  // splitmix64, as experiment::RunSeed
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::string UtcNow() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t s = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[80];
  std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return b;
}

std::string Version() { return CYBERCUE_VERSION; }

}  // namespace cybercue::session
