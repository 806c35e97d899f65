#include "cybercue/cueing/perception.h"

#include <cmath>
#include <stdexcept>

#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

void RequirePositive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string(name) + " must be finite and > 0");
}

// (tau s + 1) as descending coefficients.
std::vector<double> Lag(double tau) { return {tau, 1.0}; }

OrganModel ReadOrgan(io::YamlMap m, bool canal) {
  OrganModel o;
  o.model = m.String("model");
  const auto pos = io::Range::Positive();
  if (canal && o.model == "hosman") {
    o.gain = m.Number("gain", 1.0, pos);
    o.tau_n = m.Number("tau_n", {}, pos);
    o.tau_1 = m.Number("tau_1", {}, pos);
    o.tau_2 = m.Number("tau_2", {}, pos);
  } else if (o.model == "telban_cardullo") {
    if (!canal) o.k = m.Number("k", {}, pos);
    o.tau_l = m.Number("tau_l", {}, pos);
    o.tau_a = m.Number("tau_a", {}, pos);
    o.tau_s = m.Number("tau_s", {}, pos);
  } else {
    m.Fail("model", "'" + o.model + "' is not a " +
                        (canal ? "canal model (hosman, telban_cardullo)" : "otolith model (telban_cardullo)"));
  }
  m.Finish();
  return o;
}

}  // namespace

signal::TransferFunction CanalTf(const OrganModel& m) {
  if (m.model == "hosman") {
    RequirePositive(m.gain, "gain");
    RequirePositive(m.tau_n, "tau_n");
    RequirePositive(m.tau_1, "tau_1");
    RequirePositive(m.tau_2, "tau_2");
    // gain s (tau_n s + 1) / ((tau_1 s + 1)(tau_2 s + 1)): Hsc on s w.
    return {signal::PolyMul({m.gain, 0.0}, Lag(m.tau_n)), signal::PolyMul(Lag(m.tau_1), Lag(m.tau_2))};
  }
  if (m.model == "telban_cardullo") {
    RequirePositive(m.tau_l, "tau_l");
    RequirePositive(m.tau_a, "tau_a");
    RequirePositive(m.tau_s, "tau_s");
    return {{m.tau_l * m.tau_a, 0.0, 0.0}, signal::PolyMul(signal::PolyMul(Lag(m.tau_l), Lag(m.tau_a)), Lag(m.tau_s))};
  }
  throw std::invalid_argument("unknown canal model '" + m.model + "'");
}

signal::TransferFunction OtolithTf(const OrganModel& m) {
  if (m.model != "telban_cardullo") throw std::invalid_argument("unknown otolith model '" + m.model + "'");
  RequirePositive(m.k, "k");
  RequirePositive(m.tau_l, "tau_l");
  RequirePositive(m.tau_a, "tau_a");
  RequirePositive(m.tau_s, "tau_s");
  return {{m.k * m.tau_a, m.k}, signal::PolyMul(Lag(m.tau_l), Lag(m.tau_s))};
}

PerceptionModel LoadPerceptionFile(const std::string& file) {
  auto map = io::YamlMap::LoadFile(file);
  PerceptionModel p;
  p.file = file;
  p.name = map.String("name");
  p.canals = ReadOrgan(map.Map("canals"), true);
  p.otoliths = ReadOrgan(map.Map("otoliths"), false);
  auto th = map.Map("thresholds");
  const auto rot = th.Numbers("rotation_deg_s", 3, io::Range::Positive());
  const auto tr = th.Numbers("translation_m_s2", 3, io::Range::Positive());
  for (size_t i = 0; i < 3; ++i) {
    p.rotation_threshold[i] = rot[i] * kDegToRad;
    p.translation_threshold[i] = tr[i];
  }
  th.Finish();
  map.Finish();
  return p;
}

std::string DefaultPerceptionFile() { return config::DefaultConfigDir() + "/perception/telban-cardullo-2005.yaml"; }

std::complex<double> OrganResponse(const PerceptionModel& m, int axis, double omega) {
  return signal::FrequencyResponse(axis < 3 ? OtolithTf(m.otoliths) : CanalTf(m.canals), omega);
}

double PerceivedError(const PerceptionModel& m, int input, int output, std::complex<double> response, double omega) {
  const std::complex<double> ideal = output == input ? OrganResponse(m, input, omega) : 0.0;
  return std::abs(OrganResponse(m, output, omega) * response - ideal);
}

double AxisThreshold(const PerceptionModel& m, int axis) {
  return axis < 3 ? m.translation_threshold[static_cast<size_t>(axis)]
                  : m.rotation_threshold[static_cast<size_t>(axis - 3)];
}

std::array<std::vector<double>, 6> Perceive(const PerceptionModel& m,
                                            const std::array<const std::vector<double>*, 6>& in, double dt,
                                            washout::Hold hold) {
  const auto oto = OtolithTf(m.otoliths);
  const auto can = CanalTf(m.canals);
  std::array<std::vector<double>, 6> out;
  for (size_t c = 0; c < 6; ++c) {
    washout::HeldFilter f(c < 3 ? oto : can, dt, hold);
    const auto& u = *in[c];
    out[c].resize(u.size());
    for (size_t k = 0; k < u.size(); ++k) out[c][k] = f.Step(u[k]);
  }
  return out;
}

}  // namespace cybercue::cueing
