#include "cybercue/experiment/cache.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "cybercue/error.h"
#include "cybercue/experiment/report.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/io/text.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/units.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

using io::ReadFileBytes;

// A number, or NaN for null (how the marker writes NaN); missing is an error.
double NumberOrNull(io::YamlMap& m, const std::string& key) {
  const YAML::Node n = m.Raw(key);
  if (!n.IsDefined()) m.Fail(key, "missing required key");
  if (n.IsNull()) return kNaN;
  return m.Number(key);
}

uint64_t Unsigned(io::YamlMap& m, const std::string& key, const YAML::Node& n) {
  try {
    if (n.IsScalar()) return n.as<uint64_t>();
  } catch (const YAML::Exception&) {
  }
  m.Fail(key, "expected an unsigned 64-bit integer");
}

}  // namespace

std::string DescribeIdentifyOptions(const ident::Options& o) {
  // Every field of ident::Options. Adding one changes the size: add it here
  // (and to the cache test), then update the size.
  static_assert(sizeof(ident::Options) == 320 + sizeof(std::optional<pilot::ModelStructure>) + 8,
                "ident::Options changed: hash the new field here");
  std::ostringstream os;
  os << "model:" << ident::ToString(o.model) << ",window_start:" << io::FormatNumber(o.window_start)
     << ",seed:" << o.seed << ",bounds:";
  for (int i = 0; i < ident::kNumParams; ++i)
    os << io::FormatNumber(o.bounds.lo[i]) << "," << io::FormatNumber(o.bounds.hi[i]) << ",";
  os << "initial_state:" << static_cast<int>(o.initial_state) << ",global_search:" << o.global_search << ",initial:";
  if (o.initial) {
    for (double v : ident::ToArray(*o.initial)) os << io::FormatNumber(v) << ",";
  } else {
    os << "none,";
  }
  os << "global_method:" << static_cast<int>(o.global_method) << ",max_global_evaluations:" << o.max_global_evaluations
     << ",min_window_samples:" << o.min_window_samples << ",noise_ar_order:" << o.noise_ar_order
     << ",run_ticks:" << o.run_ticks << ",window_start_explicit:" << o.window_start_explicit
     << ",min_window_seconds:" << io::FormatNumber(o.min_window_seconds) << ",min_vaf:" << io::FormatNumber(o.min_vaf)
     << ",target_omega:";
  for (double w : o.target_omega) os << io::FormatNumber(w) << ",";
  os << "disturbance_omega:";
  for (double w : o.disturbance_omega) os << io::FormatNumber(w) << ",";
  // A pilot-model structure only when given (the default's text unchanged).
  if (o.structure) os << "structure:" << pilot::Describe(*o.structure) << ",";
  if (o.general_evaluator) os << "general_evaluator:1,";
  return os.str();
}

uint64_t UnitInputHash(const UnitSetup& setup, const Unit& u) {
  std::ostringstream os;
  os << kUnitFormat << "\nconfig:" << setup.config_bytes << "\ncondition:" << u.condition.name << ","
     << io::FormatNumber(u.condition.K) << "," << io::FormatNumber(u.condition.omega) << "\n";
  os << "identify:" << DescribeIdentifyOptions(UnitIdentifyOptions(setup, u)) << "\n";
  if (!u.washout_file.empty()) os << "washout:" << ReadFileBytes(u.washout_file) << "\n";
  // (Only a condition given as a map has settings: the hash of every other stays as it was.)
  if (u.settings && !u.settings->Describe().empty()) os << "settings:" << u.settings->Describe() << "\n";
  uint64_t h = Fnv1a(os.str());
  if (u.pilot) {
    const auto& p = *u.pilot;
    std::ostringstream ps;
    ps << "pilot:" << io::FormatNumber(p.K_v) << "," << io::FormatNumber(p.T_L) << "," << io::FormatNumber(p.tau_v)
       << "," << io::FormatNumber(p.K_m) << "," << io::FormatNumber(p.tau_m) << "," << io::FormatNumber(p.omega_nm)
       << "," << io::FormatNumber(p.zeta_nm) << "," << io::FormatNumber(p.remnant.K_n) << ","
       << io::FormatNumber(p.remnant.T_n) << "\nreps:" << setup.repetitions;
    for (int r = 1; r <= setup.repetitions; ++r) ps << "," << RunSeed(setup.seed, u.subject, u.condition.name, r);
    // (Only a pilot-model subject has these: every other hash stays as it was.)
    if (u.pilot_model) {
      ps << "\npilot_model:" << ReadFileBytes(u.pilot_model->source) << "\nvalues:";
      for (double x : u.pilot_values) ps << io::FormatNumber(x) << ",";
    }
    h = Fnv1a(ps.str(), h);
  } else {
    for (const auto& f : u.files) {
      h = Fnv1a("file:" + fs::path(f).filename().string() + "\n", h);
      h = Fnv1a(ReadFileBytes(f), h);
    }
  }
  return h;
}

std::optional<UnitSummary> LoadFinishedUnit(const std::string& marker, uint64_t hash) {
  if (!fs::exists(marker)) return std::nullopt;
  std::optional<io::YamlMap> parsed;
  try {
    parsed = io::YamlMap::LoadFile(marker);
  } catch (const InputError&) {
    return std::nullopt;  // not YAML (overwritten, truncated by hand): redo the unit
  }
  io::YamlMap& m = *parsed;
  // Another format (an older cybercue) or other inputs: stale, redo.
  if (!m.Has("format") || !m.node()["format"].IsScalar() || m.String("format") != kUnitFormat) return std::nullopt;
  if (m.String("input_hash") != io::Hex64(hash)) return std::nullopt;
  // The current format with the current hash: everything as written, strictly.
  UnitSummary s;
  s.subject = m.String("subject");
  s.condition = m.String("condition");
  s.model = m.String("model");
  m.Check(s.model == "multimodal" || s.model == "visual", "model", "expected multimodal or visual");
  s.runs = static_cast<int>(m.Integer("runs", {}, io::Range{1, 1e9}));
  (void)m.Strings("run_files");
  const YAML::Node seeds = m.Raw("remnant_seeds");
  if (!seeds.IsSequence()) m.Fail("remnant_seeds", "expected a list of seeds");
  for (const auto& e : seeds) (void)Unsigned(m, "remnant_seeds", e);
  (void)Unsigned(m, "identify_seed", m.Raw("identify_seed"));
  s.true_vaf_single_run = NumberOrNull(m, "true_vaf_single_run");
  (void)m.Number("seconds", {}, io::Range::NonNegative());
  io::YamlMap sum = m.Map("summary");
  std::vector<std::string> cols(kSummaryColumns.begin(), kSummaryColumns.end());
  sum.RequireExactly(cols);
  for (size_t i = 0; i < kSummaryColumns.size(); ++i) s.values[i] = NumberOrNull(sum, kSummaryColumns[i]);
  if (m.Has("model_params")) {
    io::YamlMap mp = m.Map("model_params");
    for (const auto& k : mp.Keys()) s.model_params.emplace_back(k, NumberOrNull(mp, k));
    mp.Finish();
  }
  io::YamlMap q = m.Map("quality");
  s.fit.at_bound = q.Strings("at_bound");
  s.fit.near_bound = q.Strings("near_bound");
  s.fit.nonfinite_se = q.Strings("nonfinite_se");
  s.fit.low_vaf = q.Bool("low_vaf");
  s.fit.min_vaf = q.Number("min_vaf");
  q.Finish();
  m.Finish();
  s.reused = true;
  return s;
}

void WriteUnitMarker(const std::string& marker, uint64_t hash, const Unit& u, const UnitSummary& s,
                     const std::vector<std::string>& runs, const std::vector<uint64_t>& seeds, uint64_t ident_seed) {
  std::ostringstream os;
  os << "{\n  \"format\": " << JsonString(kUnitFormat) << ",\n  \"input_hash\": " << JsonString(io::Hex64(hash))
     << ",\n  \"subject\": " << JsonString(u.subject) << ",\n  \"condition\": " << JsonString(u.condition.name)
     << ",\n  \"model\": " << JsonString(s.model) << ",\n  \"runs\": " << s.runs << ",\n  \"run_files\": [";
  for (size_t i = 0; i < runs.size(); ++i) os << (i ? ", " : "") << JsonString(runs[i]);
  os << "],\n  \"remnant_seeds\": [";
  for (size_t i = 0; i < seeds.size(); ++i) os << (i ? ", " : "") << seeds[i];
  os << "],\n  \"identify_seed\": " << ident_seed
     << ",\n  \"true_vaf_single_run\": " << JsonNumber(s.true_vaf_single_run)
     << ",\n  \"seconds\": " << JsonNumber(s.seconds) << ",\n  \"summary\": {";
  for (size_t i = 0; i < kSummaryColumns.size(); ++i)
    os << (i ? ", " : "") << "\"" << kSummaryColumns[i] << "\": " << JsonNumber(s.values[i]);
  auto list = [&](const std::vector<std::string>& v) {
    os << "[";
    for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << JsonString(v[i]);
    os << "]";
  };
  os << "}";
  if (!s.model_params.empty()) {  // only with a model file: the default's marker unchanged
    os << ",\n  \"model_params\": {";
    for (size_t i = 0; i < s.model_params.size(); ++i)
      os << (i ? ", " : "") << JsonString(s.model_params[i].first) << ": " << JsonNumber(s.model_params[i].second);
    os << "}";
  }
  os << ",\n  \"quality\": {\"at_bound\": ";
  list(s.fit.at_bound);
  os << ", \"near_bound\": ";
  list(s.fit.near_bound);
  os << ", \"nonfinite_se\": ";
  list(s.fit.nonfinite_se);
  os << ", \"low_vaf\": " << (s.fit.low_vaf ? "true" : "false") << ", \"min_vaf\": " << JsonNumber(s.fit.min_vaf)
     << "}\n}\n";
  io::WriteTextFile(marker, os.str());
}

}  // namespace cybercue::experiment
