#include "cybercue/experiment/plan.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/model_file.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/ident/structure.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/io/text.h"
#include "cybercue/io/schema.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::experiment {
namespace fs = std::filesystem;

namespace {

uint64_t SplitMix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// Run files of one folder, sorted: run CSVs or host LCM logs. A folder may
// hold both only when they pair up, every .lcm beside a .csv of the same stem
// and vice versa (what `cybercue session` writes: the run CSV plus the host's
// log of the same run); each run then counts once, read from its CSV. An
// unpaired mix is refused (a host run logged both ways would otherwise count
// twice, or a run would silently be left out). Subfolders (a session's
// training/ and aborted/) are not looked into. Rejects an empty or missing
// folder.
std::vector<std::string> RunFilesIn(const fs::path& dir, const std::string& where) {
  if (!fs::is_directory(dir)) throw InputError(where + ": missing folder " + dir.string());
  std::vector<std::string> csv, lcm;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const auto ext = e.path().extension().string();
    if (ext == ".csv") csv.push_back(e.path().string());
    if (ext == ".lcm") lcm.push_back(e.path().string());
  }
  std::sort(csv.begin(), csv.end());
  std::sort(lcm.begin(), lcm.end());
  if (!csv.empty() && !lcm.empty()) {
    auto stems = [](const std::vector<std::string>& files) {
      std::set<std::string> s;
      for (const auto& f : files) s.insert(fs::path(f).stem().string());
      return s;
    };
    const std::set<std::string> cs = stems(csv), ls = stems(lcm);
    std::string unpaired;
    for (const auto& s : ls)
      if (!cs.count(s)) {
        unpaired = s + ".lcm has no " + s + ".csv";
        break;
      }
    if (unpaired.empty())
      for (const auto& s : cs)
        if (!ls.count(s)) {
          unpaired = s + ".csv has no " + s + ".lcm";
          break;
        }
    if (!unpaired.empty())
      throw InputError(where + ": " + dir.string() + " holds both run CSVs and .lcm host logs that do not pair up (" +
                       unpaired + "); keep one kind per folder, or a .csv beside every .lcm");
    return csv;  // paired: each run once, from its CSV
  }
  if (csv.empty()) csv = lcm;
  if (csv.empty()) throw InputError(where + ": no run files (*.csv or *.lcm) in " + dir.string());
  return csv;
}

std::string Poly(const std::vector<double>& c) {
  std::string s;
  for (size_t i = 0; i < c.size(); ++i) {
    const size_t power = c.size() - 1 - i;
    if (c[i] == 0.0 && c.size() > 1) continue;
    if (!s.empty()) s += " + ";
    if (power == 0 || c[i] != 1.0) s += io::FormatNumber(c[i]) + (power >= 1 ? " " : "");
    if (power >= 1) s += "s";
    if (power >= 2) s += "^" + std::to_string(power);
  }
  return s.empty() ? "0" : s;
}

std::string Numbers(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ",") + io::FormatNumber(x);
  return s;
}

// The plan's conditions (plan->conditions, plan->settings): known, unique, at
// least one; each a name or a map (ConditionSettings). Returns the names in
// plan order; seen gets them too.
std::vector<std::string> LoadConditions(io::YamlMap& root, const std::string& file, const config::TaskConfig& cfg,
                                        Plan* plan, std::set<std::string>* seen_out) {
  // Conditions: known, unique, at least one; each a name or a map.
  const YAML::Node list = root.Raw("conditions");
  if (!list.IsDefined() || list.IsNull()) root.Fail("conditions", "missing required key");
  if (!list.IsSequence()) root.Fail("conditions", "expected a list of condition names or maps");
  if (list.size() == 0) root.Fail("conditions", "empty list");
  std::vector<std::string> names;
  std::set<std::string>& seen = *seen_out;
  auto resolve = [&](const std::string& n, const auto& fail) {
    try {
      return config::ResolveCondition(cfg, n);
    } catch (const InputError&) {
      std::vector<std::string> known;
      for (const auto& c : cfg.conditions) known.push_back(c.name);
      fail("unknown condition '" + n + "' (configured in " + cfg.file + ": " + io::Join(known) +
           "; or a pair k<K>-w<omega>)");
    }
    return washout::Condition{};
  };
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    if (e.IsScalar()) {
      const std::string n = e.Scalar();
      if (!seen.insert(n).second) root.Fail("conditions", "condition '" + n + "' listed twice");
      plan->conditions.push_back(resolve(n, [&](const std::string& m) { root.Fail("conditions", m); }));
      names.push_back(n);
      continue;
    }
    if (!e.IsMap()) root.Fail("conditions", "element " + std::to_string(i) + " is neither a condition name nor a map");
    io::YamlMap m(e, file, "conditions[" + std::to_string(i) + "]");
    const std::string n = m.String("name");
    m.Check(!n.empty() && n.find('/') == std::string::npos && n != "." && n != "..", "name",
            "expected a name usable as a folder name");
    if (!seen.insert(n).second) m.Fail("name", "condition '" + n + "' listed twice");
    washout::Condition c = resolve(m.String("washout"), [&](const std::string& msg) { m.Fail("washout", msg); });
    c.name = n;
    auto st = std::make_shared<ConditionSettings>();
    st->task = cfg.task;
    if (m.Has("controlled_element")) {
      config::LoadControlledElement(m.Map("controlled_element"), &st->task, &cfg.task);
      st->controlled_element = true;
    }
    if (m.Has("forcing")) {
      config::LoadForcing(m.Map("forcing"), &st->task);
      st->forcing = true;
    }
    if (m.Has("display")) {
      io::YamlMap d = m.Map("display");
      PlanSchema().Read(d, "conditions[].display.", *st);
      d.Finish();
      st->display = true;
    }
    m.Finish();
    plan->conditions.push_back(c);
    plan->settings[n] = st;
    names.push_back(n);
  }

  return names;
}

// A simulated subject in one condition: a pilot file's keys (the seed's
// Fig. 4 pilot), or a pilot-model file and its parameters by the file's names.
void ReadSubjectPilot(io::YamlMap m, const std::string& plan_file, Unit* u) {
  if (!m.Has("model")) {
    u->pilot = config::ParsePilotMap(m);
    return;
  }
  const std::string f = io::ResolveRelative(m.String("model"), plan_file);
  if (!fs::is_regular_file(f)) m.Fail("model", "no such pilot-model file " + f);
  auto model = std::make_shared<pilot::ModelStructure>(config::LoadModelFile(f));
  std::vector<std::string> keys = model->Names();
  keys.push_back("model");
  keys.push_back("remnant");
  m.RequireExactly(keys);
  std::vector<double> v;
  // Within the file's bounds: a truth the identifier's box excludes could
  // never be recovered, and a lag or delay below zero is no pilot.
  for (const auto& p : model->params) v.push_back(m.Number(p.name, std::nullopt, io::Range::Closed(p.lo, p.hi)));
  const pilot::RemnantParams remnant = config::ReadRemnant(m.Map("remnant"));
  try {  // the structure's own checks of the values (finite, proper)
    pilot::StructuredPilot check(*model, v, remnant, 0.01, 1, false);
  } catch (const std::invalid_argument& e) {
    m.Fail("model", std::string("parameters of ") + f + ": " + e.what());
  }
  u->pilot = ident::SeedFromValues(*model, v);
  u->pilot->remnant = remnant;
  u->pilot_values = std::move(v);
  u->pilot_model = std::move(model);
}

}  // namespace

std::string ConditionSettings::ElementText() const {
  auto term = [](const std::string& p) { return p.find(" + ") == std::string::npos ? p : "(" + p + ")"; };
  return term(Poly(task.aircraft_tf.num)) + " / " + term(Poly(task.aircraft_tf.den));
}

std::string ConditionSettings::Describe() const {
  std::string s;
  if (controlled_element)
    s += "controlled_element:" + Numbers(task.aircraft_tf.num) + "/" + Numbers(task.aircraft_tf.den) + "/" +
         aircraft::ToString(task.integrator.kind) + "," + io::FormatNumber(task.integrator.rtol) + "," +
         io::FormatNumber(task.integrator.atol) + "," + std::to_string(task.integrator.order) + ";";
  if (forcing)
    for (const auto* f : {&task.target, &task.disturbance})
      s += "forcing:" + Numbers(f->omega) + "/" + Numbers(f->amplitude) + "/" + Numbers(f->phase) + ";";
  if (display) s += "display:" + io::FormatNumber(display_gain) + ";";
  return s;
}

uint64_t Fnv1a(const void* data, size_t size, uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t RunSeed(uint64_t master, const std::string& subject, const std::string& condition, int repetition) {
  return SplitMix64(Fnv1a(std::to_string(master) + "/" + subject + "/" + condition + "/" + std::to_string(repetition)));
}

uint64_t IdentifySeed(uint64_t master, const std::string& subject, const std::string& condition) {
  return SplitMix64(Fnv1a(std::to_string(master) + "/" + subject + "/" + condition + "/identify"));
}

const io::Schema<Plan, ConditionSettings>& PlanSchema() {
  using C = ConditionSettings;
  static const io::Schema<Plan, ConditionSettings> s = [] {
    io::Schema<Plan, ConditionSettings> x;
    x.Declared({"conditions", "list of names or maps", "", "required", ">= 1, each once",
                "in the order of the figures: a condition name of the experiment config or `k<K>-w<omega>` (a "
                "washout), or a map of the `conditions[]` keys below (see *Conditions*)"});
    x.Declared({"conditions[].name", "string", "", "required", "a folder name, each once",
                "the condition's name: its folder, its rows in summary.csv and stats.json, the figures"});
    x.Declared({"conditions[].washout", "condition name", "", "required",
                "a condition of the experiment config, or `k<K>-w<omega>`",
                "its Eq. (1) K and omega (the plan's `washouts` may still fly a chain file in the condition)"});
    x.Declared({"conditions[].controlled_element", "map", "", "the config's `aircraft`", "proper, at least one state",
                "the experiment config's `aircraft` block (`num`, `den` in descending powers of s, `integrator`, "
                "default the config's): the element the subject controls. At least one state: the task integrates "
                "the element and gives the motion its rate and acceleration, so a gain K is given as K/(τ s + 1) "
                "with τ well below the forcing's periods (`den: [0.01, 1]`)"});
    x.Declared({"conditions[].forcing", "map", "", "the config's `forcing`", "",
                "the experiment config's `forcing` block (`base_period_s`, `target`, `disturbance`; the "
                "disturbance is pre-shaped through the condition's element): the forcing flown, and the "
                "frequencies identification (the unit-root rule, the window's common period) and the describing "
                "functions use"});
    x.Number<double, C>(
        "conditions[].display.gain", [](C& c) -> double& { return c.display_gain; }, "", 1.0, io::Range::Positive(),
        "G: the compensatory display shows G·e. A simulated subject perceives G·e, so its pilot file's K_v is per "
        "displayed error and the K_v identified on the recorded e is G·K_v");
    x.Integer<int>(
         "repetitions", [](Plan& p) -> int& { return p.repetitions; }, {}, io::Range::Closed(1, 1000),
         "runs per subject and condition; with `data`, when given, every condition folder must hold exactly that "
         "many runs")
        .DefaultWords("required with `subjects`; none with `data`");
    x.Integer<uint64_t>(
        "seed", [](Plan& p) -> uint64_t& { return p.seed; }, 1, io::Range::NonNegative(),
        "master seed (unsigned 64-bit): every run's remnant seed and every unit's identifier seed derive from it "
        "(see *Seeds*)");
    x.Declared({"subjects.<subject>.<condition>", "pilot", "", "required for each condition",
                "conditions of the plan only",
                "simulated subjects, in the plan's order (exactly one of `subjects` and `data`): a pilot file's "
                "keys (`K_v, T_L, tau_v, K_m, tau_m, omega_nm, zeta_nm, remnant: {K_n, T_n}`, docs/pilot.md), or "
                "a pilot of a pilot-model file (`model`)"});
    x.Declared({"subjects.<subject>.<condition>.model", "path", "", "none: the Fig. 4 pilot",
                "an existing pilot-model file",
                "a pilot of that structure (config/models/), flown by `pilot::StructuredPilot`: the map then holds "
                "exactly the file's parameters by name, each within the file's bounds, and `remnant: {K_n, T_n}` "
                "(see *Simulated subjects of any structure*)"});
    x.Declared({"data", "path", "", "none", "a folder; exactly one of `subjects` and `data`",
                "recorded runs: `DIR/<subject>/<condition>/*.csv` (or `*.lcm`), the subjects the sub-folders of "
                "DIR sorted by name, the repetitions each folder's runs sorted by name"});
    x.Declared({"washouts.<condition>", "path", "", "none: the condition's Eq. (1) chain",
                "an existing chain file; a condition of the plan; simulated subjects only",
                "a washout chain file (config/washout/ format) flown in the condition in place of its Eq. (1) "
                "chain, as `simulate --washout`; the condition keeps its name, K and omega (see *Washout chains*)"});
    return x;
  }();
  return s;
}

Plan LoadPlan(const std::string& file, const config::TaskConfig& cfg) {
  io::YamlMap root = io::YamlMap::LoadFile(file);
  Plan plan;
  plan.file = file;

  std::set<std::string> seen;
  const std::vector<std::string> names = LoadConditions(root, file, cfg, &plan, &seen);

  if (root.Has("washouts")) {
    io::YamlMap w = root.Map("washouts");
    for (const auto& k : w.Keys()) {
      if (!seen.count(k)) w.Fail(k, "condition '" + k + "' is not in conditions [" + io::Join(names) + "]");
      const std::string f = io::ResolveRelative(w.String(k), file);
      if (!fs::is_regular_file(f)) w.Fail(k, "no such washout file " + f);
      (void)config::LoadChainSpec(f);  // a bad chain fails here, naming its own file and key
      plan.washouts[k] = f;
    }
    w.Finish();
  }

  const bool has_subjects = root.Has("subjects");
  const bool has_data = root.Has("data");
  if (has_subjects == has_data)
    throw InputError(file + ": give exactly one of 'subjects' (simulated) and 'data' (recorded)");
  plan.recorded = has_data;
  PlanSchema().ReadKey(root, "seed", plan);
  if (!plan.recorded || root.Has("repetitions")) PlanSchema().ReadKey(root, "repetitions", plan);

  if (!plan.recorded) {
    io::YamlMap subjects = root.Map("subjects");
    plan.subjects = subjects.Keys();
    if (plan.subjects.empty()) root.Fail("subjects", "no subjects");
    for (const auto& s : plan.subjects) {
      io::YamlMap sm = subjects.Map(s);
      std::vector<std::string> keys = sm.Keys();
      for (const auto& k : keys)
        if (!seen.count(k)) sm.Fail(k, "condition '" + k + "' is not in conditions [" + io::Join(names) + "]");
      for (const auto& c : plan.conditions) {
        if (!sm.Has(c.name)) subjects.Fail(s, "subject '" + s + "' has no pilot for condition '" + c.name + "'");
        Unit u;
        u.subject = s;
        u.condition = c;
        ReadSubjectPilot(sm.Map(c.name), file, &u);
        plan.units.push_back(std::move(u));
      }
      sm.Finish();
    }
  } else {
    const std::string data = root.String("data");
    plan.data_dir = io::ResolveRelative(data, file);
    const std::string where = file + ": key 'data'";
    if (!fs::is_directory(plan.data_dir)) throw InputError(where + ": no such folder " + plan.data_dir);
    for (const auto& e : fs::directory_iterator(plan.data_dir))
      if (e.is_directory()) plan.subjects.push_back(e.path().filename().string());
    std::sort(plan.subjects.begin(), plan.subjects.end());
    if (plan.subjects.empty())
      throw InputError(where + ": empty data folder " + plan.data_dir + " (expected <subject>/<condition>/*.csv)");
    for (const auto& s : plan.subjects) {
      const fs::path sdir = fs::path(plan.data_dir) / s;
      for (const auto& e : fs::directory_iterator(sdir))
        if (e.is_directory() && !seen.count(e.path().filename().string()))
          throw InputError(where + ": subject '" + s + "' has a folder for condition '" + e.path().filename().string() +
                           "', which is not in conditions [" + io::Join(names) + "]");
      for (const auto& c : plan.conditions) {
        if (!fs::is_directory(sdir / c.name))
          throw InputError(where + ": subject '" + s + "' has no folder for condition '" + c.name + "' (" +
                           (sdir / c.name).string() + ")");
        Unit u;
        u.subject = s;
        u.condition = c;
        u.files = RunFilesIn(sdir / c.name, where);
        if (plan.repetitions > 0 && static_cast<int>(u.files.size()) != plan.repetitions)
          throw InputError(where + ": " + (sdir / c.name).string() + " holds " + std::to_string(u.files.size()) +
                           " runs, repetitions is " + std::to_string(plan.repetitions));
        plan.units.push_back(std::move(u));
      }
    }
  }
  if (plan.recorded && !plan.washouts.empty())
    root.Fail("washouts", "only with simulated subjects: recorded runs carry the motion they were flown with");
  for (auto& u : plan.units) {
    if (const auto it = plan.washouts.find(u.condition.name); it != plan.washouts.end()) u.washout_file = it->second;
    if (const auto it = plan.settings.find(u.condition.name); it != plan.settings.end()) u.settings = it->second;
  }
  root.Finish();
  return plan;
}

}  // namespace cybercue::experiment
