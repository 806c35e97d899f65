// cybercue criterion: Schroeder's rotational fidelity figures per condition.
#include <cmath>
#include <cstdio>
#include <string>

#include "command.h"
#include "cybercue/config/criterion_file.h"
#include "cybercue/fidelity/schroeder.h"
#include "cybercue/config/task_config.h"

namespace cybercue::app {
namespace {

struct CriterionOptions {
  std::string config;
  bool json = false;
};

std::string JsonNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

int RunCriterion(const CriterionOptions& o) {
  const auto cfg = config::LoadTaskConfig(o.config.empty() ? config::DefaultTaskFile() : o.config);
  const auto crit = config::LoadSchroederCriterion(cfg.criterion_file);
  if (o.json) {
    std::printf("{\"conditions\": [");
    for (size_t i = 0; i < cfg.conditions.size(); ++i) {
      const auto& c = cfg.conditions[i];
      const auto p = fidelity::Evaluate(crit, c);
      std::printf(
          "%s\n  {\"name\": \"%s\", \"K\": %s, \"omega\": %s, \"gain\": %s, \"phase_deg\": %s, \"region\": \"%s\"}",
          i ? "," : "", c.name.c_str(), JsonNumber(c.K).c_str(), JsonNumber(c.omega).c_str(),
          JsonNumber(p.gain).c_str(), JsonNumber(p.phase_deg).c_str(), p.region.c_str());
    }
    std::printf("\n]}\n");
    return 0;
  }
  std::printf("Schroeder rotational criterion at %g rad/s (%s)\n", crit.frequency, cfg.criterion_file.c_str());
  std::printf("%-12s %6s %8s %8s %10s  %s\n", "condition", "K", "omega", "gain", "phase_deg", "region");
  for (const auto& c : cfg.conditions) {
    const auto p = fidelity::Evaluate(crit, c);
    std::printf("%-12s %6.3g %8.3g %8.3f %10.2f  %s\n", c.name.c_str(), c.K, c.omega, p.gain, p.phase_deg,
                p.region.c_str());
  }
  return 0;
}

Registrar criterion_command{
    "criterion", "Print Schroeder's rotational fidelity figures (gain, phase at 1 rad/s, region) per condition",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<CriterionOptions>();
      sub.add_option("--config", o->config, "Task file (default: shipped config/roll-tracking.yaml)");
      sub.add_flag("--json", o->json, "Print JSON: {\"conditions\": [{name, K, omega, gain, phase_deg, region}]}");
      return [o] { return RunCriterion(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
