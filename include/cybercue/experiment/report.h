#pragma once
// The experiment's outputs after the batch: summary.csv, stats.json,
// criterion.json and report.md (formats in docs/experiment.md).
#include <string>
#include <vector>

#include "cybercue/config/task_config.h"
#include "cybercue/experiment/runner.h"
#include "cybercue/experiment/stats.h"
#include "cybercue/io/json.h"

namespace cybercue::experiment {

// Statistics of one summary column across conditions.
struct ParameterStats {
  std::string name;
  std::vector<std::string> conditions;  // all plan conditions
  std::vector<MeanCi> by_condition;     // same order; n = 0 where undefined
  // ANOVA over the conditions where the parameter is defined (finite for at
  // least one subject) and the subjects with a value in every one of them.
  std::vector<std::string> anova_conditions;
  std::vector<std::string> anova_subjects;
  bool anova_valid = false;
  Anova anova;
  std::string anova_note;  // why not valid
  struct Pair {
    std::string a, b;
    PairedT test;
    double p_bonferroni = 0;
  };
  std::vector<Pair> pairwise;  // every pair of anova_conditions, plan order
};

// Stats for every summary column; y from units (plan order). With
// exclude_flagged, flagged units count as missing values.
std::vector<ParameterStats> ComputeStats(const Plan& plan, const std::vector<UnitSummary>& units,
                                         bool exclude_flagged = false);

void WriteSummaryCsv(const std::string& path, const std::vector<UnitSummary>& units);
// Reads summary.csv back (values, flags, error). InputError naming the line.
std::vector<UnitSummary> ReadSummaryCsv(const std::string& path);
// The pilot-model file's parameter names that summary.csv adds after its
// quality columns: every unit's model_params not among kSummaryColumns, in
// first-seen order (none for the built-in models).
std::vector<std::string> ModelParamColumns(const std::vector<UnitSummary>& units);
// stats.json: "statistics" names the set "parameters" holds ("all units", or
// "unflagged units" with exclude_flagged), the other set follows as
// "parameters_unflagged" (or "parameters_all"); "flagged_units" lists the
// flagged units with their flags (and a failed unit's error).
void WriteStatsJson(const std::string& path, const Plan& plan, const std::vector<UnitSummary>& units,
                    const std::vector<ParameterStats>& stats, const std::vector<ParameterStats>& other,
                    bool exclude_flagged);
void WriteCriterionJson(const std::string& path, const config::TaskConfig& cfg, const Plan& plan);
// report.md; stats is the default set (ExperimentOptions::exclude_flagged),
// other the other one (shown when a unit is flagged).
void WriteReport(const std::string& path, const ExperimentOptions& options, const ExperimentResult& result,
                 const std::vector<ParameterStats>& stats, const std::vector<ParameterStats>& other,
                 const std::vector<std::string>& figures);

// JSON text: the one writer (io/json.h).
using io::JsonNumber;
using io::JsonString;

}  // namespace cybercue::experiment
