#include "cybercue/config/pilot_file.h"

#include <string>
#include <vector>

namespace cybercue::config {

using namespace pilot;  // the pilot types this loader fills
namespace {

using io::Range;

// The field ranges, one place for the YAML and the identifier-result form.
// Wide enough for any plausible human operator, narrow enough to catch unit
// mistakes (ms for s, Hz vs rad/s only partly) and sign errors.
const Range kGainRange{0.0, 100.0, true, false};        // K_v: (0, 100]
const Range kMotionGainRange{0.0, 100.0};               // K_m: [0, 100]
const Range kLeadRange{0.0, 10.0};                      // T_L: [0, 10] s
const Range kDelayRange{0.0, 1.0};                      // tau_v, tau_m: [0, 1] s
const Range kNmFreqRange{0.0, 200.0, true, false};      // omega_nm: (0, 200] rad/s
const Range kNmDampRange{0.0, 10.0, true, false};       // zeta_nm: (0, 10]
const Range kRemnantGainRange{0.0, 100.0};              // K_n: [0, 100] rad s^0.5
const Range kRemnantTimeRange{0.0, 10.0, true, false};  // T_n: (0, 10] s

const std::vector<std::string> kModelKeys = {"K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"};

void ReadModel(io::YamlMap& m, PilotParams* p) {
  p->K_v = m.Number("K_v", {}, kGainRange);
  p->T_L = m.Number("T_L", {}, kLeadRange);
  p->tau_v = m.Number("tau_v", {}, kDelayRange);
  p->K_m = m.Number("K_m", {}, kMotionGainRange);
  p->tau_m = m.Number("tau_m", {}, kDelayRange);
  p->omega_nm = m.Number("omega_nm", {}, kNmFreqRange);
  p->zeta_nm = m.Number("zeta_nm", {}, kNmDampRange);
}

PilotParams Parse(io::YamlMap root) {
  PilotParams p;
  if (root.node()["parameters"].IsDefined()) {
    // Identifier result: {"model": ..., "parameters": {K_v..zeta_nm}, ...}.
    io::YamlMap params = root.Map("parameters");
    params.RequireExactly(kModelKeys);
    ReadModel(params, &p);
    p.remnant.K_n = 0.0;
    return p;
  }
  std::vector<std::string> keys = kModelKeys;
  keys.push_back("remnant");
  root.RequireExactly(keys);
  ReadModel(root, &p);
  p.remnant = ReadRemnant(root.Map("remnant"));
  return p;
}

}  // namespace

RemnantParams ReadRemnant(io::YamlMap rem) {
  rem.RequireExactly({"K_n", "T_n"});
  RemnantParams r;
  r.K_n = rem.Number("K_n", {}, kRemnantGainRange);
  r.T_n = rem.Number("T_n", {}, kRemnantTimeRange);
  return r;
}

PilotParams ParsePilotText(const std::string& text, const std::string& label) {
  return Parse(io::YamlMap::FromString(text, label));
}

PilotParams ParsePilotMap(const io::YamlMap& map) { return Parse(map); }

PilotParams LoadPilotFile(const std::string& path) { return Parse(io::YamlMap::LoadFile(path)); }

}  // namespace cybercue::config
