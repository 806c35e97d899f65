#include "cybercue/pilot/model_structure.h"

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "cybercue/pilot/pilot_model.h"

namespace cybercue::pilot {

std::string ToString(ChannelInput v) {
  switch (v) {
    case ChannelInput::kError:
      return "error";
    case ChannelInput::kAttitude:
      return "attitude";
    case ChannelInput::kRate:
      return "rate";
    case ChannelInput::kAcceleration:
      return "acceleration";
  }
  return "?";
}

std::string ToString(Equalisation v) {
  switch (v) {
    case Equalisation::kGain:
      return "gain";
    case Equalisation::kLead:
      return "lead";
    case Equalisation::kLagLead:
      return "lag-lead";
    case Equalisation::kDoubleLead:
      return "double-lead";
  }
  return "?";
}

std::string ToString(Vestibular v) {
  switch (v) {
    case Vestibular::kNone:
      return "none";
    case Vestibular::kCanals:
      return "canals";
    case Vestibular::kOtoliths:
      return "otoliths";
  }
  return "?";
}

const char* RoleUnit(ParamRole r) {
  switch (r) {
    case ParamRole::kGain:
    case ParamRole::kZetaNm:
      return "-";
    case ParamRole::kOmegaNm:
      return "rad/s";
    default:
      return "s";
  }
}

int ChannelSpec::derivative() const {
  return input == ChannelInput::kRate ? 1 : input == ChannelInput::kAcceleration ? 2 : 0;
}

int ModelStructure::Find(const std::string& n) const {
  for (size_t i = 0; i < params.size(); ++i)
    if (params[i].name == n) return static_cast<int>(i);
  return -1;
}

bool ModelStructure::has_motion() const { return motion_channel() >= 0; }

std::vector<std::string> ModelStructure::Names() const {
  std::vector<std::string> n;
  for (const auto& p : params) n.push_back(p.name);
  return n;
}

std::vector<double> ModelStructure::Starts() const {
  std::vector<double> s;
  for (const auto& p : params) s.push_back(p.start);
  return s;
}

int ModelStructure::visual_channel() const {
  for (size_t c = 0; c < channels.size(); ++c)
    if (!channels[c].motion()) return static_cast<int>(c);
  return -1;
}

int ModelStructure::motion_channel() const {
  for (size_t c = 0; c < channels.size(); ++c)
    if (channels[c].motion()) return static_cast<int>(c);
  return -1;
}

ModelStructure ModelStructure::WithoutMotion() const {
  ModelStructure m;
  m.name = name;
  m.source = source;
  std::vector<int> map(params.size(), -1);
  std::vector<int> cmap(channels.size(), -1);
  for (size_t c = 0; c < channels.size(); ++c)
    if (!channels[c].motion()) {
      cmap[c] = static_cast<int>(m.channels.size());
      m.channels.push_back(channels[c]);
    }
  for (size_t i = 0; i < params.size(); ++i) {
    const ModelParam& p = params[i];
    if (p.channel >= 0 && cmap[static_cast<size_t>(p.channel)] < 0) continue;
    map[i] = static_cast<int>(m.params.size());
    ModelParam q = p;
    q.channel = p.channel < 0 ? -1 : cmap[static_cast<size_t>(p.channel)];
    m.params.push_back(q);
  }
  auto re = [&](int i) { return i < 0 ? -1 : map[static_cast<size_t>(i)]; };
  for (auto& c : m.channels) {
    c.gain = re(c.gain);
    c.lead = re(c.lead);
    c.lead2 = re(c.lead2);
    c.lag = re(c.lag);
    c.delay = re(c.delay);
  }
  m.omega_nm = re(omega_nm);
  m.zeta_nm = re(zeta_nm);
  return m;
}

namespace {

// Relative degree of a proper rational function.
int RelativeDegree(const signal::TransferFunction& tf) {
  auto deg = [](const std::vector<double>& p) {
    size_t i = 0;
    while (i + 1 < p.size() && p[i] == 0.0) ++i;
    return static_cast<int>(p.size() - 1 - i);
  };
  return deg(tf.den) - deg(tf.num);
}

}  // namespace

void ModelStructure::Validate() const {
  auto bad = [&](const std::string& what) { throw std::invalid_argument("model " + name + ": " + what); };
  std::set<std::string> seen;
  for (const auto& p : params) {
    if (p.name.empty()) bad("a parameter has no name");
    if (!seen.insert(p.name).second) bad("parameter name '" + p.name + "' is used twice");
    if (!(std::isfinite(p.lo) && std::isfinite(p.hi) && p.lo < p.hi))
      bad(p.name + ": bounds must be finite with lo < hi");
    if (!(p.start >= p.lo && p.start <= p.hi)) bad(p.name + ": start outside its bounds");
  }
  const int n = static_cast<int>(params.size());
  auto in = [&](int i) { return i >= 0 && i < n; };
  if (!in(omega_nm) || !in(zeta_nm)) bad("the neuromuscular block needs omega and zeta");
  if (!(params[static_cast<size_t>(omega_nm)].lo > 0.0) || !(params[static_cast<size_t>(zeta_nm)].lo > 0.0))
    bad("neuromuscular omega and zeta need lower bounds > 0");
  if (channels.empty()) bad("no channels");
  int visual = 0, motion = 0;
  for (const auto& c : channels) {
    (c.motion() ? motion : visual)++;
    if (!in(c.gain) || !in(c.delay)) bad("channel " + c.name + " needs a gain and a delay");
    const bool lead = c.equalisation != Equalisation::kGain;
    if (lead != in(c.lead)) bad("channel " + c.name + ": lead parameter does not match its equalisation");
    if ((c.equalisation == Equalisation::kDoubleLead) != in(c.lead2))
      bad("channel " + c.name + ": second lead does not match its equalisation");
    if ((c.equalisation == Equalisation::kLagLead) != in(c.lag))
      bad("channel " + c.name + ": lag does not match its equalisation");
    if (params[static_cast<size_t>(c.delay)].lo < 0.0) bad("channel " + c.name + ": delay lower bound < 0");
    if (in(c.lead) && params[static_cast<size_t>(c.lead)].lo < 0.0) bad("channel " + c.name + ": lead lower bound < 0");
    if (in(c.lead2) && params[static_cast<size_t>(c.lead2)].lo < 0.0)
      bad("channel " + c.name + ": second lead lower bound < 0");
    if (in(c.lag) && !(params[static_cast<size_t>(c.lag)].lo > 0.0))
      bad("channel " + c.name + ": lag lower bound must be > 0");
    if (c.motion() && params[static_cast<size_t>(c.gain)].lo < 0.0)
      bad("channel " + c.name + ": motion gain lower bound < 0 (the channel enters u negated)");
    // Proper: numerator degree (lead terms + derivative) <= denominator
    // degree (Hnm 2, lag 1, vestibular relative degree).
    const int num = (c.equalisation == Equalisation::kGain         ? 0
                     : c.equalisation == Equalisation::kDoubleLead ? 2
                                                                   : 1) +
                    c.derivative();
    const int den = 2 + (in(c.lag) ? 1 : 0) + RelativeDegree(VestibularTf(c.vestibular));
    if (num > den)
      bad("channel " + c.name + ": " + ToString(c.equalisation) + " on " + ToString(c.input) + " with vestibular " +
          ToString(c.vestibular) + " is improper (more zeros than poles)");
  }
  if (visual != 1) bad("needs exactly one channel with input error");
  if (motion > 1) bad("at most one motion channel");
}

std::string Describe(const ModelStructure& m) {
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  std::string s = "name:" + m.name + ",source:" + m.source + ",omega_nm:" + std::to_string(m.omega_nm) +
                  ",zeta_nm:" + std::to_string(m.zeta_nm) + ",params:";
  for (const auto& p : m.params)
    s += p.name + "/" + std::to_string(static_cast<int>(p.role)) + "/" + std::to_string(p.channel) + "/" + num(p.lo) +
         "/" + num(p.hi) + "/" + num(p.start) + ";";
  s += "channels:";
  for (const auto& c : m.channels)
    s += c.name + "/" + ToString(c.input) + "/" + ToString(c.equalisation) + "/" + ToString(c.vestibular) + "/" +
         std::to_string(c.gain) + "/" + std::to_string(c.lead) + "/" + std::to_string(c.lead2) + "/" +
         std::to_string(c.lag) + "/" + std::to_string(c.delay) + ";";
  return s;
}

signal::TransferFunction VestibularTf(Vestibular v) {
  switch (v) {
    case Vestibular::kNone:
      return {{1.0}, {1.0}};
    case Vestibular::kCanals:
      return SemicircularCanalTf();
    case Vestibular::kOtoliths:
      return {{13.2, 1.0}, signal::PolyMul({5.33, 1.0}, {0.66, 1.0})};
  }
  return {{1.0}, {1.0}};
}

double VestibularSlowTimeConstant(Vestibular v) {
  return v == Vestibular::kCanals ? 5.9 : v == Vestibular::kOtoliths ? 5.33 : 0.0;
}

signal::TransferFunction ChannelTf(const ModelStructure& m, int ci, const std::vector<double>& v) {
  const ChannelSpec& c = m.channels[static_cast<size_t>(ci)];
  auto val = [&](int i) { return v[static_cast<size_t>(i)]; };
  const double K = val(c.gain);
  std::vector<double> num{K};
  std::vector<double> den{1.0};
  if (c.lead >= 0) num = signal::PolyMul(num, {val(c.lead), 1.0});
  if (c.lead2 >= 0) num = signal::PolyMul(num, {val(c.lead2), 1.0});
  if (c.lag >= 0) den = signal::PolyMul(den, {val(c.lag), 1.0});
  const int d = c.derivative();
  if (d == 1) num = signal::PolyMul(num, {1.0, 0.0});
  if (d == 2) num = signal::PolyMul(num, {1.0, 0.0, 0.0});
  const double w = val(m.omega_nm), z = val(m.zeta_nm);
  signal::TransferFunction tf{num, den};
  tf = signal::Series(tf, VestibularTf(c.vestibular));
  return signal::Series(tf, {{w * w}, {1.0, 2.0 * z * w, w * w}});
}

double ChannelDelay(const ModelStructure& m, int c, const std::vector<double>& v) {
  return v[static_cast<size_t>(m.channels[static_cast<size_t>(c)].delay)];
}

std::complex<double> ChannelResponse(const ModelStructure& m, int c, const std::vector<double>& v, double omega) {
  return signal::FrequencyResponse(ChannelTf(m, c, v), omega) *
         std::exp(std::complex<double>(0.0, -omega * ChannelDelay(m, c, v)));
}

}  // namespace cybercue::pilot
