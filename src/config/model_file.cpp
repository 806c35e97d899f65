#include "cybercue/config/model_file.h"

#include <stdexcept>

#include "cybercue/error.h"

namespace cybercue::config {
namespace {

using pilot::ParamRole;

// One parameter block {name, lo, hi, start}: bounds finite, lo < hi,
// lo <= start <= hi, and the role's own range (time constants and delays
// >= 0, a lag > 0, neuromuscular omega and zeta > 0).
int ReadParam(io::YamlMap& parent, const std::string& key, ParamRole role, int channel, pilot::ModelStructure* m) {
  io::YamlMap p = parent.Map(key);
  pilot::ModelParam q;
  q.role = role;
  q.channel = channel;
  q.name = p.String("name");
  if (q.name.empty()) p.Fail("name", "must not be empty");
  if (m->Find(q.name) >= 0) p.Fail("name", "parameter name '" + q.name + "' is used twice in the model");
  const bool positive = role == ParamRole::kLag || role == ParamRole::kOmegaNm || role == ParamRole::kZetaNm;
  io::Range r = positive ? io::Range::Positive() : (role == ParamRole::kGain ? io::Range{} : io::Range::NonNegative());
  q.lo = p.Number("lo", std::nullopt, r);
  q.hi = p.Number("hi", std::nullopt, r);
  if (!(q.lo < q.hi)) p.Fail("hi", "must be greater than lo (" + std::to_string(q.lo) + ")");
  q.start = p.Number("start", std::nullopt, io::Range::Closed(q.lo, q.hi));
  p.Finish();
  m->params.push_back(q);
  return static_cast<int>(m->params.size()) - 1;
}

template <typename E>
E ReadEnum(io::YamlMap& m, const std::string& key, std::initializer_list<E> values) {
  const std::string s = m.String(key);
  std::string list;
  for (E v : values) {
    if (pilot::ToString(v) == s) return v;
    list += (list.empty() ? "" : ", ") + pilot::ToString(v);
  }
  m.Fail(key, "unknown value '" + s + "' (expected one of " + list + ")");
}

}  // namespace

pilot::ModelStructure ParseModelMap(io::YamlMap root) {
  pilot::ModelStructure m;
  m.source = root.file();
  m.name = root.String("name");
  if (m.name.empty()) root.Fail("name", "must not be empty");
  std::vector<io::YamlMap> chans = root.MapList("channels");
  if (chans.empty()) root.Fail("channels", "needs at least one channel");
  for (auto& cm : chans) {
    pilot::ChannelSpec c;
    const int ci = static_cast<int>(m.channels.size());
    c.name = cm.String("name");
    if (c.name.empty()) cm.Fail("name", "must not be empty");
    for (const auto& o : m.channels)
      if (o.name == c.name) cm.Fail("name", "channel name '" + c.name + "' is used twice");
    using pilot::ChannelInput;
    using pilot::Equalisation;
    using pilot::Vestibular;
    c.input = ReadEnum(
        cm, "input", {ChannelInput::kError, ChannelInput::kAttitude, ChannelInput::kRate, ChannelInput::kAcceleration});
    c.equalisation =
        ReadEnum(cm, "equalisation",
                 {Equalisation::kGain, Equalisation::kLead, Equalisation::kLagLead, Equalisation::kDoubleLead});
    c.vestibular = ReadEnum(cm, "vestibular", {Vestibular::kNone, Vestibular::kCanals, Vestibular::kOtoliths});
    if (c.motion())
      for (const auto& o : m.channels)
        if (o.motion()) cm.Fail("input", "a second motion channel (at most one channel on the motion)");
    if (!c.motion())
      for (const auto& o : m.channels)
        if (!o.motion()) cm.Fail("input", "a second channel with input error (at most one)");
    if (!c.motion() && c.vestibular != Vestibular::kNone)
      cm.Fail("vestibular", "must be none for a channel with input error (the vestibular organs sense motion)");
    c.gain = ReadParam(cm, "gain", ParamRole::kGain, ci, &m);
    if (c.motion() && m.params.back().lo < 0.0)
      cm.Fail("gain", "lo must be >= 0 for a motion channel (it enters u negated)");
    const bool lead = c.equalisation != Equalisation::kGain;
    const bool lead2 = c.equalisation == Equalisation::kDoubleLead;
    const bool lag = c.equalisation == Equalisation::kLagLead;
    auto optional = [&](const char* key, bool needed, ParamRole role) {
      if (needed) return ReadParam(cm, key, role, ci, &m);
      if (cm.Has(key)) cm.Fail(key, "not used by equalisation " + pilot::ToString(c.equalisation));
      return -1;
    };
    c.lead = optional("lead", lead, ParamRole::kLead);
    c.lead2 = optional("lead2", lead2, ParamRole::kLead2);
    c.lag = optional("lag", lag, ParamRole::kLag);
    c.delay = ReadParam(cm, "delay", ParamRole::kDelay, ci, &m);
    m.channels.push_back(c);
    {
      // Proper: zeros (leads, the input's derivative) <= poles (Hnm, the
      // lag, the vestibular block's relative degree).
      const int num = (lead ? 1 : 0) + (lead2 ? 1 : 0) + c.derivative();
      const signal::TransferFunction v = pilot::VestibularTf(c.vestibular);
      const int rel = static_cast<int>(v.den.size()) - static_cast<int>(v.num.size());
      if (num > 2 + (lag ? 1 : 0) + rel)
        cm.Fail("equalisation", pilot::ToString(c.equalisation) + " on input " + pilot::ToString(c.input) +
                                    " with vestibular " + pilot::ToString(c.vestibular) +
                                    " is improper (more zeros than poles)");
    }
    cm.Finish();
  }
  if (m.visual_channel() < 0) root.Fail("channels", "needs one channel with input error");
  // The shared block's parameters after the channels' (the order of results).
  {
    io::YamlMap nm = root.Map("neuromuscular");
    m.omega_nm = ReadParam(nm, "omega", ParamRole::kOmegaNm, -1, &m);
    m.zeta_nm = ReadParam(nm, "zeta", ParamRole::kZetaNm, -1, &m);
    nm.Finish();
  }
  root.Finish();
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(root.file() + ": " + e.what());
  }
  return m;
}

pilot::ModelStructure LoadModelFile(const std::string& path) { return ParseModelMap(io::YamlMap::LoadFile(path)); }

pilot::ModelStructure ParseModelText(const std::string& text, const std::string& label) {
  return ParseModelMap(io::YamlMap::FromString(text, label));
}

}  // namespace cybercue::config
