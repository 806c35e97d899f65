#include "cybercue/washout/roll_washout.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace cybercue::washout {

std::vector<Condition> SeedConditions() {
  const double inf = std::numeric_limits<double>::infinity();
  return {{"no-motion", 0.0, inf}, {"k0.5-w0.5", 0.5, 0.5}, {"k1-w0.5", 1.0, 0.5}, {"one-to-one", 1.0, 0.0}};
}

bool ParseConditionName(const std::string& name, Condition* out) {
  // k<number>-w<number>
  if (name.size() < 4 || name[0] != 'k') return false;
  const auto dash = name.find("-w");
  if (dash == std::string::npos) return false;
  const std::string ks = name.substr(1, dash - 1);
  const std::string ws = name.substr(dash + 2);
  char* end = nullptr;
  const double K = std::strtod(ks.c_str(), &end);
  if (ks.empty() || *end != '\0' || !std::isfinite(K) || K < 0) return false;
  double w;
  if (ws == "inf") {
    w = std::numeric_limits<double>::infinity();
  } else {
    w = std::strtod(ws.c_str(), &end);
    if (ws.empty() || *end != '\0' || !std::isfinite(w) || w < 0) return false;
  }
  *out = {name, K, w};
  return true;
}

bool IsNoMotion(const Condition& c) { return c.K == 0.0 || std::isinf(c.omega); }

signal::TransferFunction RollWashoutTf(const Condition& c) {
  if (IsNoMotion(c)) return {{0.0}, {1.0}};
  if (c.omega == 0.0) return {{c.K}, {1.0}};
  return {{c.K, 0.0}, {1.0, c.omega}};
}

}  // namespace cybercue::washout
