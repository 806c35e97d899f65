#include "cybercue/experiment/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cybercue/config/criterion_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/units.h"

namespace cybercue::experiment {
namespace {

// The report's tables and text write a missing or non-finite number as a dash.
constexpr const char* kDash = "–";

std::string FmtP(double p) {
  if (!std::isfinite(p)) return "–";
  if (p < 0.001) return "< 0.001";
  return io::FormatNumber(p, io::Fixed(3, kDash));
}

// "p = 0.123" or "p < 0.001".
std::string PEq(double p) {
  const std::string s = FmtP(p);
  return s[0] == '<' ? "p " + s : "p = " + s;
}

// Units of the summary columns, for tables and stats.json.
const std::map<std::string, std::string> kUnits = {{"K_v", "-"},
                                                   {"T_L", "s"},
                                                   {"tau_v", "s"},
                                                   {"K_m", "-"},
                                                   {"tau_m", "s"},
                                                   {"omega_nm", "rad/s"},
                                                   {"zeta_nm", "-"},
                                                   {"vaf_total", "%"},
                                                   {"vaf_visual", "%"},
                                                   {"vaf_motion", "%"},
                                                   {"vaf_visual_partial", "%"},
                                                   {"vaf_motion_partial", "%"},
                                                   {"rms_e", "deg"},
                                                   {"rms_u", "deg"}};

std::string JoinFlags(const std::vector<std::string>& flags) {
  std::string s;
  for (const auto& f : flags) s += (s.empty() ? "" : ";") + f;
  return s;
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace

std::vector<ParameterStats> ComputeStats(const Plan& plan, const std::vector<UnitSummary>& units,
                                         bool exclude_flagged) {
  std::map<std::pair<std::string, std::string>, const UnitSummary*> by;
  for (const auto& u : units)
    if (!(exclude_flagged && u.flagged())) by[{u.subject, u.condition}] = &u;
  std::vector<ParameterStats> out;
  for (size_t col = 0; col < kSummaryColumns.size(); ++col) {
    ParameterStats ps;
    ps.name = kSummaryColumns[col];
    auto value = [&](const std::string& s, const std::string& c) {
      auto it = by.find({s, c});
      return it == by.end() ? kNaN : it->second->values[col];
    };
    for (const auto& c : plan.conditions) {
      ps.conditions.push_back(c.name);
      std::vector<double> x;
      for (const auto& s : plan.subjects) x.push_back(value(s, c.name));
      const MeanCi m = MeanConfidence(x);
      ps.by_condition.push_back(m);
      if (m.n > 0) ps.anova_conditions.push_back(c.name);
    }
    // Subjects complete over the conditions where the parameter exists.
    for (const auto& s : plan.subjects) {
      bool complete = true;
      for (const auto& c : ps.anova_conditions) complete &= std::isfinite(value(s, c));
      if (complete) ps.anova_subjects.push_back(s);
    }
    if (ps.anova_conditions.size() < 2) {
      ps.anova_note = "defined in fewer than 2 conditions";
    } else if (ps.anova_subjects.size() < 2) {
      ps.anova_note = "fewer than 2 subjects with a value in every condition";
    } else {
      std::vector<std::vector<double>> y;
      for (const auto& s : ps.anova_subjects) {
        std::vector<double> row;
        for (const auto& c : ps.anova_conditions) row.push_back(value(s, c));
        y.push_back(row);
      }
      ps.anova = RepeatedMeasuresAnova(y);
      ps.anova_valid = std::isfinite(ps.anova.p);
      if (!ps.anova_valid) ps.anova_note = "no variation";
    }
    const int m = static_cast<int>(ps.anova_conditions.size() * (ps.anova_conditions.size() - 1) / 2);
    for (size_t i = 0; i < ps.anova_conditions.size(); ++i)
      for (size_t j = i + 1; j < ps.anova_conditions.size(); ++j) {
        ParameterStats::Pair pr;
        pr.a = ps.anova_conditions[i];
        pr.b = ps.anova_conditions[j];
        std::vector<double> a, b;
        for (const auto& s : plan.subjects) {
          a.push_back(value(s, pr.a));
          b.push_back(value(s, pr.b));
        }
        pr.test = PairedTTest(a, b);
        pr.p_bonferroni = Bonferroni(pr.test.p, m);
        ps.pairwise.push_back(pr);
      }
    out.push_back(std::move(ps));
  }
  return out;
}

std::vector<std::string> ModelParamColumns(const std::vector<UnitSummary>& units) {
  std::vector<std::string> cols;
  for (const auto& u : units)
    for (const auto& [name, v] : u.model_params) {
      (void)v;
      if (std::find(kSummaryColumns.begin(), kSummaryColumns.end(), name) != kSummaryColumns.end()) continue;
      if (std::find(cols.begin(), cols.end(), name) == cols.end()) cols.push_back(name);
    }
  return cols;
}

static double ModelParam(const UnitSummary& u, const std::string& name) {
  for (const auto& [n, v] : u.model_params)
    if (n == name) return v;
  return kNaN;
}

void WriteSummaryCsv(const std::string& path, const std::vector<UnitSummary>& units) {
  const std::vector<std::string> extra = ModelParamColumns(units);
  std::ostringstream os;
  os << "subject,condition";
  for (const char* c : kSummaryColumns) os << "," << c;
  for (const char* c : kSummaryQualityColumns) os << "," << c;
  for (const auto& c : extra) os << "," << CsvCell(c);
  os << "\n";
  for (const auto& u : units) {
    os << u.subject << "," << u.condition;
    for (double v : u.values) os << "," << io::FormatNumber(v);
    os << "," << JoinFlags(u.flags) << "," << CsvCell(u.error) << "," << (u.flagged() ? 1 : 0);
    for (const auto& c : extra) os << "," << io::FormatNumber(ModelParam(u, c));
    os << "\n";
  }
  io::WriteTextFile(path, os.str());
}

std::vector<UnitSummary> ReadSummaryCsv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) throw InputError(path + ": cannot open");
  std::vector<UnitSummary> out;
  char line[4096];
  int ln = 0;
  std::vector<std::string> extra;  // a model file's parameter columns after the quality columns
  const size_t nbase = 2 + kSummaryColumns.size() + kSummaryQualityColumns.size();
  while (std::fgets(line, sizeof line, f)) {
    ++ln;
    if (ln == 1) {
      std::string h(line);
      while (!h.empty() && (h.back() == '\n' || h.back() == '\r')) h.pop_back();
      const std::vector<std::string> head = SplitCsvLine(h);
      for (size_t i = nbase; i < head.size(); ++i) extra.push_back(head[i]);
      continue;
    }
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    if (s.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(s);
    const size_t ncells = nbase + extra.size();
    if (cells.size() != ncells) {
      std::fclose(f);
      throw InputError(path + ":" + std::to_string(ln) + ": expected " + std::to_string(ncells) + " cells");
    }
    UnitSummary u;
    u.subject = cells[0];
    u.condition = cells[1];
    for (size_t i = 0; i < kSummaryColumns.size(); ++i)
      u.values[i] = cells[2 + i] == "nan" ? kNaN : std::stod(cells[2 + i]);
    const size_t q = 2 + kSummaryColumns.size();
    std::stringstream fs(cells[q]);
    for (std::string flag; std::getline(fs, flag, ';');)
      if (!flag.empty()) u.flags.push_back(flag);
    u.error = cells[q + 1];
    for (size_t i = 0; i < extra.size(); ++i)
      u.model_params.emplace_back(extra[i], cells[nbase + i] == "nan" ? kNaN : std::stod(cells[nbase + i]));
    out.push_back(u);
  }
  std::fclose(f);
  return out;
}

namespace {

// The "parameters" object of stats.json for one set of statistics.
void WriteParameters(std::ostringstream& os, const std::vector<ParameterStats>& stats) {
  os << "{";
  for (size_t k = 0; k < stats.size(); ++k) {
    const auto& ps = stats[k];
    os << (k ? "," : "") << "\n    " << JsonString(ps.name) << ": {\n      \"unit\": " << JsonString(kUnits.at(ps.name))
       << ",\n      \"by_condition\": {";
    for (size_t i = 0; i < ps.conditions.size(); ++i) {
      const auto& m = ps.by_condition[i];
      os << (i ? "," : "") << "\n        " << JsonString(ps.conditions[i]) << ": {\"n\": " << m.n
         << ", \"mean\": " << JsonNumber(m.mean) << ", \"sd\": " << JsonNumber(m.sd) << ", \"ci95\": ["
         << JsonNumber(m.lo) << ", " << JsonNumber(m.hi) << "]}";
    }
    os << "\n      },\n      \"anova\": ";
    if (!ps.anova_valid) {
      os << "null,\n      \"anova_note\": " << JsonString(ps.anova_note);
    } else {
      os << "{\"conditions\": [";
      for (size_t i = 0; i < ps.anova_conditions.size(); ++i)
        os << (i ? ", " : "") << JsonString(ps.anova_conditions[i]);
      os << "], \"subjects\": " << ps.anova_subjects.size() << ", \"F\": " << JsonNumber(ps.anova.F)
         << ", \"df1\": " << JsonNumber(ps.anova.df1) << ", \"df2\": " << JsonNumber(ps.anova.df2)
         << ", \"p\": " << JsonNumber(ps.anova.p) << ", \"ss_conditions\": " << JsonNumber(ps.anova.ss_conditions)
         << ", \"ss_subjects\": " << JsonNumber(ps.anova.ss_subjects)
         << ", \"ss_error\": " << JsonNumber(ps.anova.ss_error) << "}";
    }
    os << ",\n      \"pairwise\": [";
    for (size_t i = 0; i < ps.pairwise.size(); ++i) {
      const auto& p = ps.pairwise[i];
      os << (i ? "," : "") << "\n        {\"a\": " << JsonString(p.a) << ", \"b\": " << JsonString(p.b)
         << ", \"n\": " << p.test.n << ", \"mean_difference\": " << JsonNumber(p.test.mean_difference)
         << ", \"t\": " << JsonNumber(p.test.t) << ", \"df\": " << JsonNumber(p.test.df)
         << ", \"p\": " << JsonNumber(p.test.p) << ", \"p_bonferroni\": " << JsonNumber(p.p_bonferroni)
         << ", \"significant\": " << (std::isfinite(p.p_bonferroni) && p.p_bonferroni < 0.05 ? "true" : "false") << "}";
    }
    os << (ps.pairwise.empty() ? "]" : "\n      ]") << "\n    }";
  }
  os << "\n  }";
}

}  // namespace

void WriteStatsJson(const std::string& path, const Plan& plan, const std::vector<UnitSummary>& units,
                    const std::vector<ParameterStats>& stats, const std::vector<ParameterStats>& other,
                    bool exclude_flagged) {
  std::ostringstream os;
  os << "{\n  \"confidence_level\": 0.95,\n  \"conditions\": [";
  for (size_t i = 0; i < plan.conditions.size(); ++i) os << (i ? ", " : "") << JsonString(plan.conditions[i].name);
  os << "],\n  \"subjects\": [";
  for (size_t i = 0; i < plan.subjects.size(); ++i) os << (i ? ", " : "") << JsonString(plan.subjects[i]);
  os << "],\n  \"flagged_units\": [";
  bool first = true;
  for (const auto& u : units) {
    if (!u.flagged()) continue;
    os << (first ? "" : ",") << "\n    {\"subject\": " << JsonString(u.subject)
       << ", \"condition\": " << JsonString(u.condition) << ", \"flags\": [";
    for (size_t i = 0; i < u.flags.size(); ++i) os << (i ? ", " : "") << JsonString(u.flags[i]);
    os << "]" << (u.error.empty() ? "" : ", \"error\": " + JsonString(u.error)) << "}";
    first = false;
  }
  os << (first ? "]" : "\n  ]")
     << ",\n  \"statistics\": " << JsonString(exclude_flagged ? "unflagged units" : "all units")
     << ",\n  \"parameters\": ";
  WriteParameters(os, stats);
  os << ",\n  " << JsonString(exclude_flagged ? "parameters_all" : "parameters_unflagged") << ": ";
  WriteParameters(os, other);
  os << "\n}\n";
  io::WriteTextFile(path, os.str());
}

void WriteCriterionJson(const std::string& path, const config::TaskConfig& cfg, const Plan& plan) {
  const auto crit = config::LoadSchroederCriterion(cfg.criterion_file);
  std::ostringstream os;
  os << "{\n  \"file\": " << JsonString(cfg.criterion_file) << ",\n";
  // The task's axis, for the figures' labels (absent: roll, the seed's).
  if (cfg.axis != "roll") os << "  \"axis\": " << JsonString(cfg.axis) << ",\n";
  os << "  \"frequency_rad_s\": " << JsonNumber(crit.frequency) << ",\n  \"fallback\": " << JsonString(crit.fallback)
     << ",\n  \"regions\": [";
  for (size_t i = 0; i < crit.regions.size(); ++i) {
    os << (i ? "," : "") << "\n    {\"name\": " << JsonString(crit.regions[i].name) << ", \"polygon\": [";
    for (size_t j = 0; j < crit.regions[i].polygon.size(); ++j)
      os << (j ? ", " : "") << "[" << JsonNumber(crit.regions[i].polygon[j].first) << ", "
         << JsonNumber(crit.regions[i].polygon[j].second) << "]";
    os << "]}";
  }
  os << "\n  ],\n  \"conditions\": [";
  for (size_t i = 0; i < plan.conditions.size(); ++i) {
    const auto& c = plan.conditions[i];
    const auto p = fidelity::Evaluate(crit, c);
    os << (i ? "," : "") << "\n    {\"name\": " << JsonString(c.name) << ", \"K\": " << JsonNumber(c.K)
       << ", \"omega\": " << (std::isinf(c.omega) ? "\"inf\"" : JsonNumber(c.omega))
       << ", \"gain\": " << JsonNumber(p.gain) << ", \"phase_deg\": " << JsonNumber(p.phase_deg)
       << ", \"region\": " << JsonString(p.region);
    // What a condition given as a map sets beyond its washout (absent: the config's).
    if (const auto it = plan.settings.find(c.name); it != plan.settings.end()) {
      const ConditionSettings& st = *it->second;
      if (st.controlled_element) os << ", \"controlled_element\": " << JsonString(st.ElementText());
      if (st.forcing) os << ", \"forcing\": \"plan\"";
      if (st.display) os << ", \"display_gain\": " << JsonNumber(st.display_gain);
    }
    os << "}";
  }
  os << "\n  ]\n}\n";
  io::WriteTextFile(path, os.str());
}

namespace {

// A flag code for readers: "at_bound:K_v" -> "K_v at a bound".
std::string DescribeFlag(const std::string& f, double min_vaf) {
  const auto colon = f.find(':');
  const std::string kind = f.substr(0, colon), what = colon == std::string::npos ? "" : f.substr(colon + 1);
  if (kind == "at_bound") return what + " at a bound";
  if (kind == "near_bound") return what + " within one first polish step of a bound";
  if (kind == "nonfinite_se") return what + ": standard error not finite";
  if (kind == "low_vaf") return "total VAF below " + io::FormatNumber(min_vaf, io::General(6, kDash)) + " %";
  if (kind == "failed") return "failed";
  if (f == kFlagSyntheticStick) return "a measurement run's stick was not a cockpit's device (synthetic stick)";
  if (f == kFlagTrainingWithoutAsymptote) return "training ended at max_runs without reaching the asymptote";
  return f;  // a session's own flag, as it recorded it
}

void MeansTable(std::ostringstream& os, const Plan& plan, const std::vector<ParameterStats>& stats) {
  os << "| parameter |";
  for (const auto& c : plan.conditions) os << " " << c.name << " |";
  os << " ANOVA |\n|---|";
  for (size_t i = 0; i < plan.conditions.size(); ++i) os << "---|";
  os << "---|\n";
  for (const auto& ps : stats) {
    const bool pct = kUnits.at(ps.name) == "%";
    const io::NumberFormat f = io::Fixed(pct ? 1 : 3, kDash);
    os << "| " << ps.name << " (" << kUnits.at(ps.name) << ") |";
    for (const auto& m : ps.by_condition) {
      if (m.n == 0)
        os << " – |";
      else
        os << " " << io::FormatNumber(m.mean, f) << " [" << io::FormatNumber(m.lo, f) << ", "
           << io::FormatNumber(m.hi, f) << "] |";
    }
    if (ps.anova_valid)
      os << " F(" << io::FormatNumber(ps.anova.df1, io::Fixed(0, kDash)) << ","
         << io::FormatNumber(ps.anova.df2, io::Fixed(0, kDash))
         << ") = " << io::FormatNumber(ps.anova.F, io::Fixed(2, kDash)) << ", " << PEq(ps.anova.p) << " |\n";
    else
      os << " – (" << ps.anova_note << ") |\n";
  }
}

// Where rms_e and the identification's window are: "the measurement window (t = ...)".
std::string WindowText(const ExperimentResult& r) {
  std::string window =
      "the measurement window (t = " + io::FormatNumber(r.window_start, io::Fixed(2, kDash)) + " s to the run's end" +
      (std::isfinite(r.window_seconds) ? ", " + io::FormatNumber(r.window_seconds, io::Fixed(2, kDash)) + " s" : "");
  // Recorded runs shorter than the config's run (the window alone, or cut
  // mid-flight) are identified over their last measurement_window_s.
  if (r.plan.recorded && std::isfinite(r.window_seconds))
    window += "; in a run shorter than the config's, its last " +
              io::FormatNumber(r.window_seconds, io::Fixed(2, kDash)) + " s";
  window += ")";
  return window;
}

// The task's axis when it is not the seed's roll, and the conditions a plan
// gives as maps: washout, element, forcing, display.
void ConditionsTable(std::ostringstream& os, const Plan& plan, const std::string& axis) {
  if (axis != "roll")
    os << "Axis: " << axis << " (the experiment config's `axis`): phi is the " << axis
       << " angle of the controlled element, phi_w the " << axis << " the motion presents, e = ft - phi the " << axis
       << " tracking error on the display.\n\n";
  if (!plan.settings.empty()) {
    os << "## Conditions\n\n| condition | washout K | washout omega, rad/s | controlled element | forcing | "
          "display gain |\n|---|---|---|---|---|---|\n";
    for (const auto& c : plan.conditions) {
      const auto it = plan.settings.find(c.name);
      const ConditionSettings* st = it == plan.settings.end() ? nullptr : it->second.get();
      os << "| " << c.name << " | " << io::FormatNumber(c.K, io::General(6, kDash)) << " | "
         << (std::isinf(c.omega) ? "inf" : io::FormatNumber(c.omega, io::General(6, kDash))) << " | "
         << (st && st->controlled_element ? st->ElementText() : "the config's") << " | "
         << (st && st->forcing ? "the plan's (" + std::to_string(st->task.target.omega.size()) + " + " +
                                     std::to_string(st->task.disturbance.omega.size()) + " sines)"
                               : "the config's")
         << " | " << io::FormatNumber(st ? st->display_gain : 1.0, io::General(6, kDash)) << " |\n";
    }
    os << "\n";
  }
}

}  // namespace

namespace {

// A pilot-model file's parameters that are not summary columns (a lag's
// T_I, ...), by the file's names: per unit, and their mean per condition.
void WriteModelParams(std::ostringstream& os, const std::vector<UnitSummary>& units) {
  const std::vector<std::string> cols = ModelParamColumns(units);
  if (cols.empty()) return;
  os << "\n## Model-file parameters\n\nThe pilot-model file's parameters beyond the columns above, by the file's "
        "names (summary.csv has them after `flagged`; each unit's ident.json has every parameter with its "
        "standard error).\n\n| subject | condition |";
  for (const auto& c : cols) os << " " << c << " |";
  os << "\n|---|---|";
  for (size_t i = 0; i < cols.size(); ++i) os << "---|";
  os << "\n";
  std::vector<std::string> conditions;
  for (const auto& u : units) {
    if (std::find(conditions.begin(), conditions.end(), u.condition) == conditions.end())
      conditions.push_back(u.condition);
    os << "| " << u.subject << " | " << u.condition << (u.flagged() ? " †" : "") << " |";
    for (const auto& c : cols) os << " " << io::FormatNumber(ModelParam(u, c), io::Fixed(3, kDash)) << " |";
    os << "\n";
  }
  for (const auto& cond : conditions) {
    os << "| mean | " << cond << " |";
    for (const auto& c : cols) {
      double sum = 0;
      int n = 0;
      for (const auto& u : units)
        if (u.condition == cond && std::isfinite(ModelParam(u, c))) {
          sum += ModelParam(u, c);
          ++n;
        }
      os << " " << io::FormatNumber(n ? sum / n : kNaN, io::Fixed(3, kDash)) << " |";
    }
    os << "\n";
  }
}

// ## Quality: the flag rule, then the flagged units and why.
void QualitySection(std::ostringstream& os, const ExperimentOptions& options, const ExperimentResult& r, int flagged) {
  os << "## Quality\n\nA unit is flagged when its fit has a parameter at a bound or within one first step of "
        "one, a standard error that is not finite, a total VAF below "
     << io::FormatNumber(options.identify.min_vaf, io::General(6, kDash))
     << " %, or when its session recorded a problem (training ended without reaching the asymptote, a "
        "synthetic stick), or when it failed.\n\n";
  if (flagged == 0) {
    os << "No unit is flagged.\n\n";
  } else {
    os << "| subject | condition | flags |\n|---|---|---|\n";
    for (const auto& u : r.units) {
      if (!u.flagged()) continue;
      std::string why;
      for (const auto& f : u.flags) why += (why.empty() ? "" : "; ") + DescribeFlag(f, options.identify.min_vaf);
      if (!u.error.empty()) why += ": " + u.error;
      os << "| " << u.subject << " | " << u.condition << " | " << why << " |\n";
    }
    os << "\n";
  }
}

// ## Pairwise comparisons: one column per pair of the plan's conditions,
// the Bonferroni-corrected p of each parameter.
void PairwiseTable(std::ostringstream& os, const Plan& plan, const std::vector<ParameterStats>& stats,
                   const ExperimentOptions& options) {
  os << "\n## Pairwise comparisons (paired t-tests, Bonferroni-corrected p), "
     << (options.exclude_flagged ? "units not flagged" : "all units") << "\n\n| parameter |";
  // Columns: the pairs of the plan's conditions.
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i < plan.conditions.size(); ++i)
    for (size_t j = i + 1; j < plan.conditions.size(); ++j)
      pairs.push_back({plan.conditions[i].name, plan.conditions[j].name});
  for (const auto& p : pairs) os << " " << p.first << " vs " << p.second << " |";
  os << "\n|---|";
  for (size_t i = 0; i < pairs.size(); ++i) os << "---|";
  os << "\n";
  for (const auto& ps : stats) {
    os << "| " << ps.name << " |";
    for (const auto& p : pairs) {
      const ParameterStats::Pair* hit = nullptr;
      for (const auto& q : ps.pairwise)
        if (q.a == p.first && q.b == p.second) hit = &q;
      if (!hit)
        os << " – |";
      else
        os << " " << FmtP(hit->p_bonferroni) << (hit->p_bonferroni < 0.05 ? " *" : "") << " |";
    }
    os << "\n";
  }
  os << "\n\\* p < 0.05 after Bonferroni correction.\n\n";
}

// The figures: Fig. 6 and Fig. 7 first, then the others in their order.
void FigureLinks(std::ostringstream& os, const std::vector<std::string>& figures) {
  const std::vector<std::string> fig_order = {"fig6_schroeder.png", "fig7_parameters.png"};
  auto has_fig = [&](const std::string& f) {
    for (const auto& x : figures)
      if (x == "figures/" + f) return true;
    return false;
  };
  for (const auto& f : fig_order)
    if (has_fig(f)) os << "![" << f << "](figures/" << f << ")\n\n";
  for (const auto& f : figures) {
    bool main_fig = false;
    for (const auto& g : fig_order) main_fig |= (f == "figures/" + g);
    if (!main_fig) os << "![" << f << "](" << f << ")\n\n";
  }
}

// ## Estimates per subject: every unit's summary columns and flags.
void EstimatesTable(std::ostringstream& os, const ExperimentResult& r, const std::string& window) {
  os << "## Estimates per subject\n\n| subject | condition |";
  for (const char* c : kSummaryColumns) os << " " << c << " |";
  os << " flags |\n|---|---|";
  for (size_t i = 0; i < kSummaryColumns.size(); ++i) os << "---|";
  os << "---|\n";
  for (const auto& u : r.units) {
    os << "| " << u.subject << " | " << u.condition << (u.flagged() ? " †" : "") << " |";
    for (size_t i = 0; i < u.values.size(); ++i)
      os << " " << io::FormatNumber(u.values[i], io::Fixed(kUnits.at(kSummaryColumns[i]) == "%" ? 1 : 3, kDash))
         << " |";
    os << " " << JoinFlags(u.flags) << " |\n";
  }
  os << "\n† flagged (Quality, above). rms_e, rms_u: RMS over " << window
     << " of each run, in degrees, averaged over the repetitions. Files: summary.csv, stats.json, "
        "units/<subject>/<condition>/ (runs, average.csv, ident.json, frf.csv, model_bode.csv, unit.json).\n";
}

}  // namespace

void WriteReport(const std::string& path, const ExperimentOptions& options, const ExperimentResult& r,
                 const std::vector<ParameterStats>& stats, const std::vector<ParameterStats>& other,
                 const std::vector<std::string>& figures) {
  const Plan& plan = r.plan;
  int flagged = 0;
  for (const auto& u : r.units) flagged += u.flagged() ? 1 : 0;
  const std::string window = WindowText(r);
  std::ostringstream os;
  os << "# Experiment report\n\n"
     << "Plan `" << options.plan_file << "`: " << plan.subjects.size() << " "
     << (plan.recorded ? "recorded" : "simulated") << " subjects x " << plan.conditions.size() << " conditions";
  if (plan.repetitions > 0) os << " x " << plan.repetitions << " repetitions";
  os << (plan.recorded ? " (runs from `" + plan.data_dir + "`)" : "") << ", seed " << plan.seed << ". "
     << r.units.size() << " identifications (" << r.reused << " reused from an earlier run), "
     << "batch " << io::FormatNumber(r.seconds, io::Fixed(1, kDash)) << " s wall time with "
     << (options.jobs > 0 ? std::to_string(options.jobs) : "all") << " jobs.\n\n"
     << "Per subject and condition the repetitions were averaged sample by sample and the pilot "
        "model of the seed's Fig. 4 identified from the average (visual model for no motion, "
        "multimodal otherwise). Means with t-based 95% confidence intervals over subjects; "
        "one-way repeated-measures ANOVA across conditions (sphericity assumed); pairwise paired "
        "t-tests, Bonferroni-corrected. K_m, tau_m and the motion VAFs do not exist without motion: "
        "their statistics cover the motion conditions only. VAFs over the measurement window: "
        "vaf_total = 1 - var(u - û)/var(u); vaf_visual, vaf_motion = the channel alone, "
        "1 - var(u - û_channel)/var(u) (the motion one is near 0: the channels partly cancel); "
        "vaf_visual_partial, vaf_motion_partial = what the channel adds to the other, "
        "1 - var(u - û)/var(u - û_other) (docs/identification.md, VAF). rms_e, rms_u: RMS of e and u over "
     << window
     << " of each run, in degrees, averaged over the repetitions; not the score a session shows the pilot "
        "(session.json `score`, RMS e over the whole run, run-in included). Details: docs/experiment.md.\n\n";
  ConditionsTable(os, plan, r.axis);
  os << "Statistics: over " << (options.exclude_flagged ? "the units not flagged" : "all units") << " (the default"
     << (options.exclude_flagged ? " set by --exclude-flagged" : "; --exclude-flagged leaves flagged units out")
     << "); " << flagged << " of " << r.units.size() << " units flagged (below)"
     << (flagged ? ", marked † in the tables and in red in the figures" : "") << ".\n\n";

  for (const auto& n : r.sessions.notes) os << "> Session: " << n << "\n\n";
  if (r.sessions.sessions > 0)
    os << "Session data: " << r.sessions.sessions << " subject(s) with a session manifest; config `"
       << r.sessions.config_file
       << "` (the one the sessions were flown with); every condition folder holds "
          "exactly the measurement runs its manifest lists.\n\n";
  if (r.failed > 0)
    os << "> **" << r.failed
       << " unit(s) failed** (no estimates; their error below). The other units' results "
          "are complete.\n\n";

  if (!r.figures_note.empty()) os << "> Figures: " << r.figures_note << "\n\n";

  QualitySection(os, options, r, flagged);

  // Means tables.
  os << "## Parameters per condition: mean [95% CI], " << (options.exclude_flagged ? "units not flagged" : "all units")
     << "\n\n";
  MeansTable(os, plan, stats);
  if (flagged > 0) {
    os << "\n### The same " << (options.exclude_flagged ? "over all units" : "without the flagged units") << "\n\n";
    MeansTable(os, plan, other);
  }

  PairwiseTable(os, plan, stats, options);
  FigureLinks(os, figures);

  EstimatesTable(os, r, window);
  WriteModelParams(os, r.units);
  io::WriteTextFile(path, os.str());
}

}  // namespace cybercue::experiment
