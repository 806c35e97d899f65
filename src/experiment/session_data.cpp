#include "cybercue/experiment/session_data.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "cybercue/error.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/text.h"
#include "cybercue/io/yaml_reader.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

bool IsRunFile(const fs::path& p) { return p.extension() == ".csv" || p.extension() == ".lcm"; }

}  // namespace

std::string HashFileFnv1a64(const std::string& file) {
  if (!fs::is_regular_file(file)) throw InputError(file + ": cannot read (no such file)");
  return "fnv1a64:" + io::Hex64(Fnv1a(io::ReadFileBytes(file)));
}

std::string PlanDataDir(const std::string& plan_file) {
  try {
    const YAML::Node root = YAML::LoadFile(plan_file);
    if (!root.IsMap() || !root["data"] || !root["data"].IsScalar()) return "";
    return io::ResolveRelative(root["data"].as<std::string>(), plan_file);
  } catch (const std::exception&) {
    return "";  // LoadPlan reports the problem with file and line
  }
}

SessionCheck CheckSessions(const std::string& data_dir, const SessionReader& read, const std::string& config_file,
                           bool allow_incomplete) {
  SessionCheck out;
  if (!read || data_dir.empty() || !fs::is_directory(data_dir)) return out;
  std::vector<std::string> subjects;
  for (const auto& e : fs::directory_iterator(data_dir))
    if (e.is_directory()) subjects.push_back(e.path().filename().string());
  std::sort(subjects.begin(), subjects.end());

  std::vector<std::pair<std::string, SessionRecord>> records;
  std::vector<std::string> without;
  for (const auto& s : subjects) {
    auto rec = read((fs::path(data_dir) / s).string());
    if (rec)
      records.emplace_back(s, std::move(*rec));
    else
      without.push_back(s);
  }
  out.sessions = static_cast<int>(records.size());
  if (records.empty()) return out;
  if (!without.empty())
    out.notes.push_back("subject(s) " + io::Join(without) + " have no " + kSessionManifest +
                        ": their runs are not checked against a session");

  // One experiment config, the one the sessions were flown with.
  const auto& [s0, r0] = records.front();
  for (const auto& [s, r] : records)
    if (r.config_hash != r0.config_hash)
      throw InputError(r.manifest + ": flown with the config " + r.config_file + " (" + r.config_hash + "), but " +
                       r0.manifest + " with " + r0.config_file + " (" + r0.config_hash +
                       "); analyse sessions of different configs in separate experiments");
  if (!config_file.empty()) {
    const std::string h = HashFileFnv1a64(config_file);
    if (h != r0.config_hash)
      throw InputError("--config " + config_file + ": its hash " + h +
                       " differs from the config the session was flown with (" + r0.manifest + ": " + r0.config_file +
                       ", " + r0.config_hash + "); leave --config out to use the session's");
    out.config_file = config_file;
  } else {
    if (!fs::is_regular_file(r0.config_file))
      throw InputError(r0.manifest + ": the session's config " + r0.config_file +
                       " is not found; give --config with the file it was flown with (" + r0.config_hash + ")");
    const std::string h = HashFileFnv1a64(r0.config_file);
    if (h != r0.config_hash)
      throw InputError(r0.manifest + ": the session's config " + r0.config_file + " changed since it was flown (" + h +
                       ", recorded " + r0.config_hash + "); give --config with the file it was flown with");
    out.config_file = r0.config_file;
  }

  for (const auto& [s, r] : records) {
    const fs::path sdir = fs::path(data_dir) / s;
    if (!r.complete || r.in_progress) {
      const std::string what = std::to_string(r.measurement.size()) + " measurement run(s) recorded" +
                               (r.in_progress ? ", a run in progress" : "");
      if (!allow_incomplete)
        throw InputError(r.manifest + ": the session is not complete (" + what +
                         "); resume it with `cybercue session`, or pass --allow-incomplete to analyse the runs it has");
      out.notes.push_back(s + ": session not complete (" + what + "), analysed as it is (--allow-incomplete)");
    }
    // The run files each condition folder must hold, against those it holds.
    std::map<std::string, std::set<std::string>> expected;  // condition folder -> file names
    std::map<std::string, std::string> what;                // "<folder>/<file>" -> the run it belongs to
    for (const auto& run : r.measurement)
      for (const auto& f : run.files) {
        const fs::path rel(f);
        const std::string folder = rel.parent_path().string();
        expected[folder].insert(rel.filename().string());
        what[folder + "/" + rel.filename().string()] =
            "measurement run " + std::to_string(run.index) + " of " + run.condition;
      }
    std::set<std::string> folders;
    for (const auto& [folder, files] : expected) folders.insert(folder);
    for (const auto& e : fs::directory_iterator(sdir))
      if (e.is_directory()) folders.insert(e.path().filename().string());
    std::vector<std::string> missing, extra;
    for (const auto& folder : folders) {
      std::set<std::string> present;
      if (fs::is_directory(sdir / folder))
        for (const auto& e : fs::directory_iterator(sdir / folder))
          if (e.is_regular_file() && IsRunFile(e.path())) present.insert(e.path().filename().string());
      const auto& want = expected[folder];
      for (const auto& f : want)
        if (!present.count(f)) missing.push_back((sdir / folder / f).string() + " (" + what[folder + "/" + f] + ")");
      for (const auto& f : present)
        if (!want.count(f)) extra.push_back((sdir / folder / f).string());
    }
    if (!missing.empty() || !extra.empty()) {
      std::string msg = r.manifest + ": the run files do not match the manifest's measurement runs:";
      if (!missing.empty()) msg += " missing " + io::Join(missing);
      if (!extra.empty()) msg += std::string(missing.empty() ? "" : ";") + " not in the manifest " + io::Join(extra);
      throw InputError(msg);
    }
    for (const auto& [condition, flags] : r.flags)
      if (!flags.empty()) out.flags[{s, condition}] = flags;
  }
  return out;
}

}  // namespace cybercue::experiment
