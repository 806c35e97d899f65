#include "cybercue/cueing/omct.h"

#include <cmath>
#include <map>
#include <tuple>

#include <Eigen/Dense>

#include "cybercue/cueing/simulator_cue.h"
#include "cybercue/error.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/yaml_reader.h"
#include "cybercue/platform/motion_system.h"
#include "cybercue/units.h"

namespace cybercue::cueing {
namespace {

std::string Outputs() {
  std::string s;
  for (int i = 0; i < 6; ++i) s += (i ? ", " : "") + std::string(SimOutputName(i));
  return s;
}

int ReadOutput(io::YamlMap& m, const std::string& key, const std::string& name) {
  int o = 0;
  if (!ParseSimOutput(name, &o)) m.Fail(key, "unknown output '" + name + "' (" + Outputs() + ")");
  return o;
}

}  // namespace

std::string DefaultOmctFile() { return config::DefaultConfigDir() + "/omct/icao-9625.yaml"; }

OmctDefinition LoadOmctDefinition(const std::string& file) {
  auto map = io::YamlMap::LoadFile(file);
  OmctDefinition d;
  d.source = file;
  d.frequencies = map.Numbers("frequencies", 0, io::Range::Positive());
  if (d.frequencies.empty()) map.Fail("frequencies", "at least one frequency is required");
  d.settle_s = map.Number("settle_s", 30.0, io::Range::NonNegative());
  d.window_s = map.Number("window_s", 5.0, io::Range::Positive());
  auto tests = map.MapList("tests");
  if (tests.empty()) map.Fail("tests", "at least one test is required");
  for (auto& t : tests) {
    OmctTest x;
    x.name = t.String("name");
    const std::string in = t.String("input");
    if (!ParseChannel(in, &x.input)) t.Fail("input", "unknown channel '" + in + "' (fx, fy, fz, p, q, r)");
    x.output = ReadOutput(t, "output", t.String("output"));
    if (t.Has("cross"))
      for (const auto& c : t.Strings("cross")) x.cross.push_back(ReadOutput(t, "cross", c));
    x.amplitude = t.Number("amplitude", {}, io::Range::Positive());
    t.Finish();
    d.tests.push_back(std::move(x));
  }
  map.Finish();
  return d;
}

Complex SineFit(const std::vector<double>& t, const std::vector<double>& y, double omega) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d phi(std::cos(omega * t[i]), std::sin(omega * t[i]), 1.0);
    N += phi * phi.transpose();
    b += phi * y[i];
  }
  const Eigen::Vector3d x = N.ldlt().solve(b);
  // a cos + b sin = Re((a - j b) e^{j w t})
  return {x[0], -x[1]};
}

SineRun RunSine(const washout::ChainSpec& chain, const platform::PlatformConfig& platform, bool actuator, Channel input,
                double amplitude, double omega, double settle_s, double window_s, double dt) {
  if (!(omega > 0.0) || !std::isfinite(omega)) throw InputError("omct: frequency must be > 0");
  if (!(amplitude > 0.0) || !std::isfinite(amplitude)) throw InputError("omct: amplitude must be > 0");
  platform::PlatformConfig cfg = platform;
  cfg.motion_model.enabled = actuator;
  platform::MotionSystem ms(chain, cfg, dt);
  SimulatorCue cue(chain.cabin_point, dt);

  const double period = 2.0 * M_PI / omega;
  const double settle_cycles = std::ceil(settle_s / period - 1e-9);
  const double window_cycles = std::max(1.0, std::ceil(window_s / period - 1e-9));
  const auto first = static_cast<int64_t>(std::llround(settle_cycles * period / dt));
  const auto count = static_cast<int64_t>(std::llround(window_cycles * period / dt));
  const int64_t total = first + count + 1;  // +1: the cue lags one tick

  SineRun run;
  std::vector<double> t, u;
  std::vector<std::vector<double>> y(6);
  t.reserve(static_cast<size_t>(count));
  u.reserve(static_cast<size_t>(count));
  for (auto& v : y) v.reserve(static_cast<size_t>(count));
  const int c = static_cast<int>(input);
  double u_prev = 0.0;
  for (int64_t k = 0; k < total; ++k) {
    const double tk = static_cast<double>(k) * dt;
    washout::AircraftMotion m;
    double uk;
    if (c < 3) {
      // Specific force: a sine from zero.
      uk = amplitude * std::sin(omega * tk);
      (c == 0 ? m.fx : c == 1 ? m.fy : m.fz) = uk;
    } else {
      // Rate A cos(w t): its attitude (A/w) sin(w t) starts at 0 with zero mean.
      uk = amplitude * std::cos(omega * tk);
      const double att = amplitude / omega * std::sin(omega * tk);
      const double acc = -amplitude * omega * std::sin(omega * tk);
      if (c == 3) {
        m.p = uk;
        m.phi = att;
        m.p_dot = acc;
      }
      if (c == 4) {
        m.q = uk;
        m.theta = att;
        m.q_dot = acc;
      }
      if (c == 5) {
        m.r = uk;
        m.psi = att;
        m.r_dot = acc;
      }
    }
    const auto& out = ms.Step(m);
    if (out.limited) ++run.platform_limited_ticks;
    if (ms.washout_nonlinear_active()) ++run.washout_limited_ticks;
    if (out.model_fault) ++run.fk_faults;
    SimCue sc;
    if (cue.Step(out.model_pose, &sc) && k - 1 >= first) {
      t.push_back(static_cast<double>(k - 1) * dt);
      u.push_back(u_prev);
      for (int i = 0; i < 6; ++i) y[static_cast<size_t>(i)].push_back(sc[i]);
    }
    u_prev = uk;
  }
  run.ticks = total;
  run.limited = run.platform_limited_ticks + run.washout_limited_ticks + run.fk_faults > 0;
  const Complex cu = SineFit(t, u, omega);
  for (int i = 0; i < 6; ++i) run.response[static_cast<size_t>(i)] = SineFit(t, y[static_cast<size_t>(i)], omega) / cu;
  return run;
}

std::vector<OmctPoint> RunOmct(const OmctDefinition& def, const washout::ChainSpec& chain,
                               const platform::PlatformConfig& platform, bool actuator, double dt) {
  std::vector<OmctPoint> out;
  std::map<std::tuple<int, double, double>, SineRun> cache;
  // A planner has no transfer function to compare with: its points are
  // describing functions at the test's amplitude.
  const bool linear = HasLinearResponse(chain);
  const platform::MotionModelParams* model = actuator ? &platform.motion_model : nullptr;
  for (const auto& test : def.tests) {
    for (double w : def.frequencies) {
      const auto key = std::make_tuple(static_cast<int>(test.input), test.amplitude, w);
      auto it = cache.find(key);
      if (it == cache.end())
        it = cache
                 .emplace(key, RunSine(chain, platform, actuator, test.input, test.amplitude, w, def.settle_s,
                                       def.window_s, dt))
                 .first;
      const SineRun& run = it->second;
      Response6 lin;
      lin.fill(Complex(kNaN, kNaN));
      if (linear) lin = LinearCueResponse(chain, model, test.input, w);
      std::vector<int> outs{test.output};
      outs.insert(outs.end(), test.cross.begin(), test.cross.end());
      for (size_t i = 0; i < outs.size(); ++i) {
        OmctPoint p;
        p.test = test.name;
        p.input = test.input;
        p.output = outs[i];
        p.main = i == 0;
        p.omega = w;
        p.response = run.response[static_cast<size_t>(outs[i])];
        p.gain = std::abs(p.response);
        p.phase_deg = std::arg(p.response) * 180.0 / M_PI;
        p.limited = run.limited;
        p.amplitude = test.amplitude;
        p.analytic = lin[static_cast<size_t>(outs[i])];
        out.push_back(p);
      }
    }
  }
  return out;
}

}  // namespace cybercue::cueing
