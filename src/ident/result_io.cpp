#include "cybercue/ident/result_io.h"

#include <stdexcept>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cybercue/config/pilot_file.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/json.h"
#include "cybercue/io/number.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/ident/structure.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::ident {
namespace {}  // namespace

namespace {

using io::JsonString;

// Eq. (1) fitted to the runs: the first run's K and omega (the runs agree
// within SameWashout), null without phi.
std::string WashoutJson(const std::vector<WashoutEstimate>& w) {
  if (w.empty()) return "null";
  std::ostringstream os;
  os << "{\"K\": " << io::JsonNumber(w[0].K) << ", \"omega\": " << io::JsonNumber(w[0].omega) << ", \"per_run\": [";
  for (size_t i = 0; i < w.size(); ++i)
    os << (i ? ", " : "") << "{\"K\": " << io::JsonNumber(w[i].K) << ", \"omega\": " << io::JsonNumber(w[i].omega)
       << "}";
  os << "]}";
  return os.str();
}

std::string RemnantJson(const RemnantEstimate& e) {
  if (!e.valid) return "null";
  std::ostringstream os;
  os << "{\"K_n\": " << io::JsonNumber(e.K_n) << ", \"T_n\": " << io::JsonNumber(e.T_n)
     << ", \"std_errors\": {\"K_n\": " << io::JsonNumber(e.se_K_n) << ", \"T_n\": " << io::JsonNumber(e.se_T_n)
     << "}, \"K_n_single_run\": " << io::JsonNumber(e.K_n_single_run)
     << ", \"variance\": " << io::JsonNumber(e.variance) << ", \"share_of_var_u\": " << io::JsonNumber(e.share_of_var_u)
     << "}";
  return os.str();
}

std::string NameList(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + JsonString(v[i]);
  return s + "]";
}

// The quality flags (quality.h).
std::string QualityJson(const Quality& q) {
  std::ostringstream os;
  os << "{\"flagged\": " << (q.flagged() ? "true" : "false") << ", \"at_bound\": " << NameList(q.at_bound)
     << ", \"near_bound\": " << NameList(q.near_bound) << ", \"nonfinite_se\": " << NameList(q.nonfinite_se)
     << ", \"low_vaf\": " << (q.low_vaf ? "true" : "false") << ", \"min_vaf\": " << io::JsonNumber(q.min_vaf) << "}";
  return os.str();
}

// How the record's start was judged and handled.
std::string RecordStartJson(const RecordStart& st) {
  std::ostringstream os;
  os << "{\"at_rest\": " << (st.at_rest ? "true" : "false") << ", \"test\": " << JsonString(st.signal)
     << ", \"ratio\": " << io::JsonNumber(st.ratio) << ", \"threshold\": " << io::JsonNumber(kRestRatio)
     << ", \"slope_ratio\": " << io::JsonNumber(st.slope_ratio)
     << ", \"slope_threshold\": " << io::JsonNumber(kRestSlopeRatio)
     << ", \"initial_state\": " << JsonString(ToString(st.initial_state))
     << ", \"handling\": " << JsonString(st.handling)
     << ", \"discarded_seconds\": " << io::JsonNumber(st.discarded_seconds) << ", \"reason\": " << JsonString(st.reason)
     << "}";
  return os.str();
}

std::string Numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + io::JsonNumber(v[i]);
  return s + "]";
}

std::string ParamObject(const std::array<double, kNumParams>& v) {
  std::string s = "{";
  for (int i = 0; i < kNumParams; ++i) s += (i ? ", " : "") + JsonString(kParamNames[i]) + ": " + io::JsonNumber(v[i]);
  return s + "}";
}

// The noise model fitted and chosen; near a unit root the fit not chosen.
std::string NoiseModelJson(const NoiseModelChoice& n) {
  std::ostringstream os;
  os << "{\"chosen\": " << JsonString(n.chosen) << ", \"order\": " << n.order << ", \"ar\": " << Numbers(n.ar)
     << ", \"largest_root\": " << io::JsonNumber(n.largest_root)
     << ", \"unit_root_threshold\": " << io::JsonNumber(n.unit_root_threshold)
     << ", \"unit_root\": " << (n.unit_root ? "true" : "false")
     << ", \"describing_function_error\": {\"ar\": " << io::JsonNumber(n.df_error_ar)
     << ", \"output_error\": " << io::JsonNumber(n.df_error_output_error) << "}"
     << ", \"reason\": " << JsonString(n.reason) << ", \"alternative\": ";
  if (!n.alternative) {
    os << "null}";
    return os.str();
  }
  const FitSummary& a = *n.alternative;
  os << "{\"noise_model\": " << JsonString(a.noise_ar.empty() ? "output_error" : "ar")
     << ", \"ar\": " << Numbers(a.noise_ar);
  if (a.names.empty()) {
    os << ", \"parameters\": " << ParamObject(ToArray(a.params)) << ", \"std_errors\": " << ParamObject(a.std_errors);
  } else {
    auto named = [&](const std::vector<double>& v) {
      std::string o = "{";
      for (size_t i = 0; i < a.names.size(); ++i)
        o += (i ? ", " : "") + JsonString(a.names[i]) + ": " + io::JsonNumber(v[i]);
      return o + "}";
    };
    os << ", \"parameters\": " << named(a.values) << ", \"std_errors\": " << named(a.value_std_errors);
  }
  os << ", \"vaf_total\": " << io::JsonNumber(a.vaf_unclipped.total)
     << ", \"residual_variance\": " << io::JsonNumber(a.residual_variance)
     << ", \"log_likelihood\": " << io::JsonNumber(a.log_likelihood) << ", \"aic\": " << io::JsonNumber(a.aic)
     << ", \"bic\": " << io::JsonNumber(a.bic) << "}}";
  return os.str();
}

// A structure's parameters by the structure's names (structure.h).
std::string StructureParams(const Result::StructureEstimate& s, const std::vector<double>& v) {
  std::string o = "{";
  for (size_t i = 0; i < s.model.params.size(); ++i)
    o += (i ? ", " : "") + JsonString(s.model.params[i].name) + ": " + io::JsonNumber(v[i]);
  return o + "}";
}

// The fitted structure: its channels, their blocks and parameter names, and
// every parameter's bounds.
std::string StructureJson(const pilot::ModelStructure& m) {
  std::ostringstream os;
  os << "{\"name\": " << JsonString(m.name) << ", \"channels\": [";
  auto pname = [&](int i) { return i < 0 ? std::string("null") : JsonString(m.params[static_cast<size_t>(i)].name); };
  for (size_t c = 0; c < m.channels.size(); ++c) {
    const auto& ch = m.channels[c];
    os << (c ? ", " : "") << "{\"name\": " << JsonString(ch.name)
       << ", \"input\": " << JsonString(pilot::ToString(ch.input))
       << ", \"equalisation\": " << JsonString(pilot::ToString(ch.equalisation))
       << ", \"vestibular\": " << JsonString(pilot::ToString(ch.vestibular)) << ", \"gain\": " << pname(ch.gain)
       << ", \"lead\": " << pname(ch.lead) << ", \"lead2\": " << pname(ch.lead2) << ", \"lag\": " << pname(ch.lag)
       << ", \"delay\": " << pname(ch.delay) << "}";
  }
  os << "], \"neuromuscular\": {\"omega\": " << pname(m.omega_nm) << ", \"zeta\": " << pname(m.zeta_nm)
     << "}, \"bounds\": {";
  for (size_t i = 0; i < m.params.size(); ++i)
    os << (i ? ", " : "") << JsonString(m.params[i].name) << ": [" << io::JsonNumber(m.params[i].lo) << ", "
       << io::JsonNumber(m.params[i].hi) << "]";
  os << "}}";
  return os.str();
}

}  // namespace

std::string ToJson(const Result& r) {
  std::ostringstream os;
  const auto pv = ToArray(r.params);
  auto obj = [&](const std::array<double, kNumParams>& v) {
    os << "{";
    for (int i = 0; i < kNumParams; ++i)
      os << (i ? ", " : "") << JsonString(kParamNames[i]) << ": " << io::JsonNumber(v[i]);
    os << "}";
  };
  if (r.structure) {
    os << "{\"model\": " << JsonString(r.structure->model.name) << ",\n";
    os << " \"model_file\": " << JsonString(r.model_source) << ",\n";
    os << " \"structure\": " << StructureJson(r.structure->model) << ",\n";
    os << " \"parameters\": " << StructureParams(*r.structure, r.structure->values);
    os << ",\n \"std_errors\": " << StructureParams(*r.structure, r.structure->std_errors);
  } else {
    os << "{\"model\": " << JsonString(ToString(r.model)) << ",\n";
    if (!r.model_source.empty()) os << " \"model_file\": " << JsonString(r.model_source) << ",\n";
    os << " \"parameters\": ";
    obj(pv);
    os << ",\n \"std_errors\": ";
    obj(r.std_errors);
  }
  if (!r.notes.empty()) os << ",\n \"notes\": " << NameList(r.notes);
  os << ",\n \"vaf\": {\"total\": " << io::JsonNumber(r.vaf.total) << ", \"visual\": " << io::JsonNumber(r.vaf.visual)
     << ", \"motion\": " << io::JsonNumber(r.vaf.motion)
     << ", \"visual_partial\": " << io::JsonNumber(r.vaf.visual_partial)
     << ", \"motion_partial\": " << io::JsonNumber(r.vaf.motion_partial) << "},\n";
  os << " \"residual_variance\": " << io::JsonNumber(r.residual_variance)
     << ", \"log_likelihood\": " << io::JsonNumber(r.log_likelihood) << ", \"aic\": " << io::JsonNumber(r.aic)
     << ", \"bic\": " << io::JsonNumber(r.bic) << ",\n";
  os << " \"at_bound\": [";
  for (size_t i = 0; i < r.at_bound.size(); ++i) os << (i ? ", " : "") << JsonString(r.at_bound[i]);
  os << "], \"evaluations\": " << r.evaluations << ", \"seconds\": " << io::JsonNumber(r.seconds)
     << ", \"runs\": " << r.runs << ", \"samples\": " << r.samples
     << ",\n \"window\": {\"start\": " << io::JsonNumber(r.window_start)
     << ", \"seconds\": " << io::JsonNumber(r.window_seconds) << ", \"samples\": " << r.samples << "}"
     << ",\n \"washout\": " << WashoutJson(r.washouts) << ",\n \"remnant\": "
     << RemnantJson(r.remnant)
     // How the run-in was handled: the model simulated from rest at
     // the first sample, or the semicircular canals' slow initial state
     // estimated alongside (recordings that do not start at t = 0).
     << ",\n \"initial_state\": "
     << (r.canal_state_estimated ? (r.structure ? "\"slow_modes_estimated\"" : "\"canal_estimated\"") : "\"rest\"")
     << ",\n \"record_start\": " << RecordStartJson(r.record_start)
     << ",\n \"noise_model\": " << NoiseModelJson(r.noise_model) << ",\n \"quality\": " << QualityJson(r.quality)
     << "}\n";
  return os.str();
}

std::string FormatTable(const Result& r) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "model %s, %d run(s), %zu window samples (%.2f s from t = %.2f s)\n",
                r.structure ? r.structure->model.name.c_str() : ToString(r.model).c_str(), r.runs, r.samples,
                r.window_seconds, r.window_start);
  os << line;
  if (!r.washouts.empty()) os << "washout (Eq. (1) fitted to phi, phi_w): " << DescribeWashout(r.washouts[0]) << "\n";
  if (!r.record_start.reason.empty()) os << "record start: " << r.record_start.reason << "\n";
  os << "parameter      estimate    std.error  (white-CRB)\n";
  auto in = [&](const std::vector<std::string>& v, const std::string& name) {
    return std::find(v.begin(), v.end(), name) != v.end();
  };
  if (r.structure) {
    const auto& s = *r.structure;
    for (size_t i = 0; i < s.model.params.size(); ++i) {
      const auto& p = s.model.params[i];
      const char* mark = in(r.at_bound, p.name) ? "  AT BOUND" : in(r.quality.near_bound, p.name) ? "  NEAR BOUND" : "";
      std::snprintf(line, sizeof line, "%-9s %12.5g %12.3g %12.3g  %-5s%s\n", p.name.c_str(), s.values[i],
                    s.std_errors[i], s.std_errors_white[i], pilot::RoleUnit(p.role), mark);
      os << line;
    }
  } else {
    const auto pv = ToArray(r.params);
    const ParamLayout lay(r.model != ModelKind::kVisual);
    for (int i = 0; i < kNumParams; ++i) {
      if (!lay.IsFree(i)) {
        std::snprintf(line, sizeof line, "%-9s %12s   (not in the visual model)\n", kParamNames[i], "-");
      } else {
        auto in = [&](const std::vector<std::string>& v) {
          return std::find(v.begin(), v.end(), kParamNames[i]) != v.end();
        };
        const char* mark = in(r.at_bound) ? "  AT BOUND" : in(r.quality.near_bound) ? "  NEAR BOUND" : "";
        std::snprintf(line, sizeof line, "%-9s %12.5g %12.3g %12.3g  %-5s%s\n", kParamNames[i], pv[i], r.std_errors[i],
                      r.std_errors_white[i], kParamUnits[i], mark);
      }
      os << line;
    }
  }
  std::snprintf(line, sizeof line,
                "VAF total %.2f %%, visual %.2f %%, motion %.2f %% (channel alone, clipped at 0; unclipped "
                "visual %.1f %%, motion %.1f %%)\n",
                r.vaf.total, r.vaf.visual, r.vaf.motion, r.vaf_unclipped.visual, r.vaf_unclipped.motion);
  os << line;
  std::snprintf(line, sizeof line,
                "VAF partial visual %.2f %%, motion %.2f %% (1 - var(u - u_hat)/var(u - u_hat of the other "
                "channel))\n",
                r.vaf.visual_partial, r.vaf.motion_partial);
  os << line;
  std::snprintf(line, sizeof line,
                "residual variance %.6g rad^2, log-likelihood %.6g, AIC %.6g, BIC %.6g (%d parameters)\n",
                r.residual_variance, r.log_likelihood, r.aic, r.bic, r.num_estimated);
  os << line;
  if (r.remnant.valid) {
    std::snprintf(line, sizeof line,
                  "remnant K_n/(1 + T_n s) w: K_n %.4g +- %.2g rad s^0.5 (%.4g per run), T_n %.4g +- %.2g s, "
                  "%.1f %% of var(u)\n",
                  r.remnant.K_n, r.remnant.se_K_n, r.remnant.K_n_single_run, r.remnant.T_n, r.remnant.se_T_n,
                  r.remnant.share_of_var_u);
    os << line;
  }
  if (r.noise_ar.empty()) {
    os << "noise model: white (output error); std.error: sandwich-corrected for coloured residuals (lag " << r.hac_lag
       << ")\n";
  } else {
    os << "noise model: AR(" << r.noise_ar.size() << "), a =";
    for (double a : r.noise_ar) os << " " << a;
    os << " (prewhitened ML); std.error: sandwich CRB on whitened residuals (lag " << r.hac_lag << ")\n";
  }
  if (r.noise_model.unit_root) os << "noise model near a unit root: " << r.noise_model.reason << "\n";
  std::snprintf(line, sizeof line, "%ld model evaluations, %.3f s, seed %llu%s\n", r.evaluations, r.seconds,
                static_cast<unsigned long long>(r.seed),
                r.canal_state_estimated
                    ? (r.structure ? ", slow initial states estimated" : ", canal initial state estimated")
                    : "");
  os << line;
  if (r.quality.flagged()) {
    os << "QUALITY FLAGGED:";
    const auto reasons = r.quality.Reasons();
    for (size_t i = 0; i < reasons.size(); ++i) os << (i ? "; " : " ") << reasons[i];
    os << "\n";
  } else {
    std::snprintf(line, sizeof line,
                  "quality: no flags (no parameter at or near a bound, finite standard errors, "
                  "total VAF >= %g %%)\n",
                  r.quality.min_vaf);
    os << line;
  }
  return os.str();
}

void WriteResultJson(const std::string& path, const Result& r) { io::WriteTextFile(path, ToJson(r)); }

namespace {

// "quality" as QualityJson writes it: exactly its six keys, parameter names
// from `known` (the seed's kParamNames, or a structure's own names), and
// `flagged` consistent with the flags.
Quality ParseQuality(io::YamlMap m, const std::vector<std::string>& known) {
  m.RequireExactly({"flagged", "at_bound", "near_bound", "nonfinite_se", "low_vaf", "min_vaf"});
  Quality q;
  auto names = [&](const char* key) {
    std::vector<std::string> v = m.Strings(key);
    for (const auto& n : v)
      if (std::find(known.begin(), known.end(), n) == known.end()) m.Fail(key, "unknown parameter '" + n + "'");
    return v;
  };
  q.at_bound = names("at_bound");
  q.near_bound = names("near_bound");
  q.nonfinite_se = names("nonfinite_se");
  q.low_vaf = m.Bool("low_vaf");
  q.min_vaf = m.Number("min_vaf", std::nullopt, io::Range::Closed(0.0, 100.0));
  if (m.Bool("flagged") != q.flagged())
    m.Fail("flagged", std::string("is ") + (q.flagged() ? "false" : "true") + " but the flags say " +
                          (q.flagged() ? "flagged" : "not flagged"));
  m.Finish();
  return q;
}

// The `structure` block as StructureJson writes it, and the values of its
// parameters from `parameters`.
void ParseStructureResult(io::YamlMap& root, ResultFile* r) {
  io::YamlMap sm = root.Map("structure");
  pilot::ModelStructure m;
  m.name = sm.String("name");
  m.source = root.String("model_file");
  if (m.name != root.String("model")) root.Fail("model", "differs from structure.name '" + m.name + "'");
  io::YamlMap bounds = sm.Map("bounds");
  auto param = [&](io::YamlMap& at, const char* key, pilot::ParamRole role, int ch) {
    const YAML::Node n = at.Raw(key);
    if (!n.IsDefined() || n.IsNull()) return -1;
    const std::string name = at.String(key);
    if (m.Find(name) >= 0) at.Fail(key, "parameter '" + name + "' named twice");
    const std::vector<double> b = bounds.Numbers(name, 2);
    pilot::ModelParam p;
    p.name = name;
    p.role = role;
    p.channel = ch;
    p.lo = b[0];
    p.hi = b[1];
    m.params.push_back(p);
    return static_cast<int>(m.params.size()) - 1;
  };
  auto pick = [&](io::YamlMap& at, const char* key, auto values) {
    const std::string v = at.String(key);
    for (auto e : values)
      if (pilot::ToString(e) == v) return e;
    at.Fail(key, "unknown value '" + v + "'");
  };
  for (io::YamlMap& cm : sm.MapList("channels")) {
    pilot::ChannelSpec c;
    const int ci = static_cast<int>(m.channels.size());
    c.name = cm.String("name");
    using pilot::ChannelInput;
    using pilot::Equalisation;
    using pilot::Vestibular;
    c.input = pick(cm, "input",
                   std::initializer_list<ChannelInput>{ChannelInput::kError, ChannelInput::kAttitude,
                                                       ChannelInput::kRate, ChannelInput::kAcceleration});
    c.equalisation = pick(cm, "equalisation",
                          std::initializer_list<Equalisation>{Equalisation::kGain, Equalisation::kLead,
                                                              Equalisation::kLagLead, Equalisation::kDoubleLead});
    c.vestibular =
        pick(cm, "vestibular",
             std::initializer_list<Vestibular>{Vestibular::kNone, Vestibular::kCanals, Vestibular::kOtoliths});
    c.gain = param(cm, "gain", pilot::ParamRole::kGain, ci);
    c.lead = param(cm, "lead", pilot::ParamRole::kLead, ci);
    c.lead2 = param(cm, "lead2", pilot::ParamRole::kLead2, ci);
    c.lag = param(cm, "lag", pilot::ParamRole::kLag, ci);
    c.delay = param(cm, "delay", pilot::ParamRole::kDelay, ci);
    cm.Finish();
    m.channels.push_back(c);
  }
  io::YamlMap nm = sm.Map("neuromuscular");
  m.omega_nm = param(nm, "omega", pilot::ParamRole::kOmegaNm, -1);
  m.zeta_nm = param(nm, "zeta", pilot::ParamRole::kZetaNm, -1);
  nm.Finish();
  bounds.Finish();
  sm.Finish();
  io::YamlMap pm = root.Map("parameters");
  std::vector<std::string> names = m.Names();
  pm.RequireExactly(names);
  std::vector<double> v;
  for (auto& p : m.params) {
    v.push_back(pm.Number(p.name));
    p.start = std::clamp(v.back(), p.lo, p.hi);
  }
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    root.Fail("structure", e.what());
  }
  r->model = m.has_motion() ? ModelKind::kMultimodal : ModelKind::kVisual;
  r->params = SeedFromValues(m, v);
  r->structure = m;
  r->values = v;
}

ResultFile ParseResult(io::YamlMap root) {
  // Not a result (a pilot YAML, a run CSV, ...): say so at the key.
  if (!root.Has("parameters")) root.Fail("parameters", "missing required key (not a `cybercue identify --out` result)");
  ResultFile r;
  if (root.Has("structure")) {
    ParseStructureResult(root, &r);
    if (root.Has("quality")) r.quality = ParseQuality(root.Map("quality"), r.structure->Names());
    return r;
  }
  const std::string model = root.String("model");
  if (model == "multimodal")
    r.model = ModelKind::kMultimodal;
  else if (model == "visual")
    r.model = ModelKind::kVisual;
  else
    root.Fail("model", "expected multimodal or visual, got '" + model + "'");
  r.params = config::ParsePilotMap(root);
  if (root.Has("quality"))
    r.quality = ParseQuality(root.Map("quality"), std::vector<std::string>(kParamNames.begin(), kParamNames.end()));
  return r;
}

}  // namespace

ResultFile LoadResultFile(const std::string& path) { return ParseResult(io::YamlMap::LoadFile(path)); }

ResultFile ParseResultText(const std::string& text, const std::string& label) {
  return ParseResult(io::YamlMap::FromString(text, label));
}

}  // namespace cybercue::ident
