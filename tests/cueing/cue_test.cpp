// cueing::Cue, the door to the complete chain (cueing/cue.h), against
// independent references:
//   - closed forms: per channel (surge, sway, heave, roll, pitch, yaw) a step,
//     a ramp and a sine through washout -> limiter -> IK against the
//     continuous-time response of the channel's transfer function, integrated
//     here by RK4 on a realisation written in this file (20 substeps a tick);
//   - tilt coordination: a sustained surge settles at theta = 0.6 f_x / g and
//     the pilot feels f_x_sim = g sin(theta);
//   - rate independence: a 120 Hz file and its 100 Hz resampling;
//   - conventions: a total file and its incremental twin give the same cue.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/cue.h"
#include "cybercue/error.h"
#include "cybercue/units.h"
#include "cybercue/washout/chain.h"

namespace cybercue::washout {
// gtest prints the hold's name (not its bytes); the anonymous namespace below
// is not searched for a washout:: type's PrintTo.
static void PrintTo(Hold h, std::ostream* os) { *os << HoldName(h); }
}  // namespace cybercue::washout

namespace cybercue::cueing {
namespace {

constexpr double kDt = 0.01;
constexpr double kExactTol = 1e-9;  // of the response's peak: RK4 at dt/20 against an exact recursion
// Linear hold, sine: the chain sees the samples' linear interpolant, which
// misses the sine by at most A w^2 dt^2 / 8 (6e-5 A at 2.5 rad/s); through
// the channel that is below 1e-4 of the response's peak (measured: 3e-5).
constexpr double kSineTol = 1e-4;
// Zero-order hold against the true input: the staircase lags the input by
// dt/2 on average, i.e. an error of about (dt/2) |dy/dt| <= 0.5 w dt of the
// peak for a sine; 2 % covers w = 2 rad/s and the ramps' start.
constexpr double kZohTrueTol = 2e-2;

std::string Config(const std::string& rel) { return std::string(CYBERCUE_CONFIG_DIR) + "/" + rel; }

platform::PlatformConfig Platform() { return config::LoadPlatformConfig(Config("platform/simona.yaml")); }

// classical.yaml without its tilt channels and input limits: every channel is
// then exactly linear for one input at a time (the Euler-rate transform is
// the identity while only one rotation moves; a = f_s without rotation).
washout::ChainSpec LinearClassical() {
  auto spec = config::LoadChainSpec(Config("washout/classical.yaml"));
  std::vector<washout::ChannelSpec> keep;
  for (const auto& c : spec.channels)
    if (c.name.find("tilt") == std::string::npos) keep.push_back(c);
  spec.channels = keep;
  spec.shaping.limit.fill(washout::InputShaping::kNoLimit);
  return spec;
}

// ---- an independent continuous-time reference -------------------------------
// H(s) = N(s)/D(s) in controllable canonical form: z^(n) = u - a1 z^(n-1) - ..,
// y = b0 z^(n) + sum b_{n-i} z^(i).
struct Reference {
  std::vector<double> a, b;  // monic denominator a[0] = 1, numerator padded to n+1
  int n = 0;
  std::vector<double> x;
  explicit Reference(const signal::TransferFunction& tf) {
    n = static_cast<int>(tf.den.size()) - 1;
    for (double d : tf.den) a.push_back(d / tf.den[0]);
    b.assign(static_cast<size_t>(n + 1) - tf.num.size(), 0.0);
    for (double c : tf.num) b.push_back(c / tf.den[0]);
    x.assign(static_cast<size_t>(n), 0.0);
  }
  double Top(const std::vector<double>& s, double u) const {  // z^(n)
    double v = u;
    for (int i = 0; i < n; ++i) v -= a[static_cast<size_t>(n - i)] * s[static_cast<size_t>(i)];
    return v;
  }
  std::vector<double> Deriv(const std::vector<double>& s, double u) const {
    std::vector<double> d(static_cast<size_t>(n));
    for (int i = 0; i + 1 < n; ++i) d[static_cast<size_t>(i)] = s[static_cast<size_t>(i + 1)];
    if (n) d[static_cast<size_t>(n - 1)] = Top(s, u);
    return d;
  }
  double Output(double u) const {
    double y = b[0] * Top(x, u);
    for (int i = 0; i < n; ++i) y += b[static_cast<size_t>(n - i)] * x[static_cast<size_t>(i)];
    return y;
  }
  // RK4 over [0, h] with input u(tau).
  void Advance(const std::function<double(double)>& u, double h) {
    auto add = [](std::vector<double> s, const std::vector<double>& d, double k) {
      for (size_t i = 0; i < s.size(); ++i) s[i] += k * d[i];
      return s;
    };
    const auto k1 = Deriv(x, u(0.0));
    const auto k2 = Deriv(add(x, k1, h / 2), u(h / 2));
    const auto k3 = Deriv(add(x, k2, h / 2), u(h / 2));
    const auto k4 = Deriv(add(x, k3, h), u(h));
    for (size_t i = 0; i < x.size(); ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
};

enum class Sig { kStep, kRamp, kSine };
const char* SigName(Sig s) { return s == Sig::kStep ? "step" : s == Sig::kRamp ? "ramp" : "sine"; }
void PrintTo(Sig s, std::ostream* os) { *os << SigName(s); }

// The response at each tick to u(t) (`held`: the chain's view of the samples
// under `hold`, else the true continuous input).
std::vector<double> Respond(const signal::TransferFunction& tf, const std::function<double(double)>& u, size_t ticks,
                            washout::Hold hold, bool held) {
  Reference ref(tf);
  std::vector<double> y(ticks);
  constexpr int kSub = 20;
  for (size_t k = 0; k < ticks; ++k) {
    const double tk = static_cast<double>(k) * kDt;
    y[k] = ref.Output(u(tk));
    const double u0 = u(tk), u1 = u(tk + kDt);
    std::function<double(double)> seg;
    if (!held)
      seg = [&](double tau) { return u(tk + tau); };
    else if (hold == washout::Hold::kLinear)
      seg = [&](double tau) { return u0 + (u1 - u0) * tau / kDt; };
    else
      seg = [&](double) { return u0; };
    for (int j = 0; j < kSub; ++j) {
      const double off = j * kDt / kSub;
      ref.Advance([&](double tau) { return seg(off + tau); }, kDt / kSub);
    }
  }
  return y;
}

// channel c: 0..2 surge sway heave (fx fy fz), 3..5 roll pitch yaw (p q r)
using Param = std::tuple<int, Sig, washout::Hold>;
class ClosedFormTest : public ::testing::TestWithParam<Param> {};

TEST_P(ClosedFormTest, PoseIsTheChannelsContinuousResponse) {
  const auto [c, sig, hold] = GetParam();
  const auto chain = LinearClassical();
  const double amp = c < 3 ? 0.5 : 0.05;  // m/s^2, rad/s: the limiter stays idle
  const double w = 2.0;
  std::function<double(double)> u;
  if (sig == Sig::kStep) u = [=](double) { return amp; };
  if (sig == Sig::kRamp) u = [=](double t) { return amp * 0.2 * t; };
  if (sig == Sig::kSine) u = [=](double t) { return amp * std::sin(w * t); };
  const size_t n = 2001;
  MotionSeries m;
  m.declared = SpecificForce::kIncremental;
  m.t.resize(n);
  for (auto* v : {&m.fx, &m.fy, &m.fz, &m.p, &m.q, &m.r}) v->assign(n, 0.0);
  std::vector<double>* in[] = {&m.fx, &m.fy, &m.fz, &m.p, &m.q, &m.r};
  for (size_t k = 0; k < n; ++k) {
    m.t[k] = static_cast<double>(k) * kDt;
    (*in[c])[k] = u(m.t[k]);
  }
  CueOptions opt;
  opt.hold = hold;
  opt.actuator = false;
  const auto res = Cue(m, chain, Platform(), opt);
  ASSERT_EQ(res.limited_ticks, 0);
  ASSERT_EQ(res.washout_limited_ticks, 0);

  static const char* out_names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  static const char* chan_names[] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  const washout::ChannelSpec* ch = nullptr;
  for (const auto& s : chain.channels)
    if (s.name == chan_names[c]) ch = &s;
  ASSERT_NE(ch, nullptr);
  const auto tf = signal::Scale(washout::ChannelTf(*ch), chain.shaping.scale[static_cast<size_t>(c)]);
  const auto& got = res.table.Column(out_names[c]);
  const double unit = c < 3 ? 1.0 : kRadToDeg;

  const bool exact_true = sig == Sig::kStep || (hold == washout::Hold::kLinear && sig == Sig::kRamp);
  const auto truth = Respond(tf, u, n, hold, false);
  const auto held = Respond(tf, u, n, hold, true);
  double peak = 0.0;
  for (double v : truth) peak = std::max(peak, std::abs(v));
  ASSERT_GT(peak, 1e-4);
  double err_held = 0.0, err_true = 0.0;
  for (size_t k = 0; k < n; ++k) {
    err_held = std::max(err_held, std::abs(got[k] / unit - held[k]));
    err_true = std::max(err_true, std::abs(got[k] / unit - truth[k]));
  }
  // The discretisation is exact for the input as the hold sees it...
  EXPECT_LE(err_held, kExactTol * peak) << chan_names[c] << " " << SigName(sig);
  // ...and so, against the true input, exact where the hold is exact.
  const double tol = exact_true ? kExactTol : hold == washout::Hold::kLinear ? kSineTol : kZohTrueTol;
  EXPECT_LE(err_true, tol * peak) << chan_names[c] << " " << SigName(sig) << " peak " << peak;
  if (!exact_true) EXPECT_GT(err_true, kExactTol * peak);  // the hold matters there: the check can see it
}

std::string ClosedFormName(const ::testing::TestParamInfo<Param>& info) {
  static const char* c[] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};
  return std::string(c[std::get<0>(info.param)]) + "_" + SigName(std::get<1>(info.param)) + "_" +
         washout::HoldName(std::get<2>(info.param));
}
INSTANTIATE_TEST_SUITE_P(Channels, ClosedFormTest,
                         ::testing::Combine(::testing::Range(0, 6),
                                            ::testing::Values(Sig::kStep, Sig::kRamp, Sig::kSine),
                                            ::testing::Values(washout::Hold::kLinear, washout::Hold::kZoh)),
                         ClosedFormName);

// A hand-derived closed form for one channel, so that the RK4 reference is
// itself checked: roll = 0.6 P / w (1 - e^{-w t}) for a step P of p through
// 0.6 s/(s + w) / s.
TEST(ClosedFormTest, RollStepHandDerived) {
  MotionSeries m;
  m.declared = SpecificForce::kIncremental;
  const size_t n = 1001;
  for (size_t k = 0; k < n; ++k) {
    m.t.push_back(static_cast<double>(k) * kDt);
    m.p.push_back(0.05);
  }
  for (auto* v : {&m.fx, &m.fy, &m.fz, &m.q, &m.r}) v->assign(n, 0.0);
  CueOptions opt;
  opt.actuator = false;
  const auto res = Cue(m, LinearClassical(), Platform(), opt);
  const auto& roll = res.table.Column("roll");
  for (size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kDt;
    ASSERT_NEAR(roll[k] * kDegToRad, 0.6 * 0.05 * (1.0 - std::exp(-t)), 1e-12) << k;
  }
}

// Tilt coordination: a sustained surge f_x through the shipped classical
// chain tilts the cabin to theta = 0.6 f_x (1/g) (small-angle tilt), the
// translational channel washes out, and the pilot feels f_x_sim = g sin(theta).
TEST(TiltTest, SustainedSurgeFeelsGSinTheta) {
  const double fx = 0.4;
  MotionSeries m;
  m.declared = SpecificForce::kIncremental;
  const size_t n = 9001;  // 90 s
  for (size_t k = 0; k < n; ++k) {
    m.t.push_back(static_cast<double>(k) * kDt);
    m.fx.push_back(fx);
  }
  for (auto* v : {&m.fy, &m.fz, &m.p, &m.q, &m.r}) v->assign(n, 0.0);
  for (bool actuator : {false, true}) {
    CueOptions opt;
    opt.actuator = actuator;
    const auto res = Cue(m, config::LoadChainSpec(Config("washout/classical.yaml")), Platform(), opt);
    const double theta = res.table.Column("pitch")[n - 1] * kDegToRad;
    EXPECT_NEAR(theta, 0.6 * fx * 0.10197162, 1e-7);  // the file's 1/g
    EXPECT_NEAR(res.table.Column("x")[n - 1], 0.0, 1e-5);
    EXPECT_NEAR(res.table.Column("f_x_sim")[n - 2], kGravity * std::sin(theta), 1e-6) << actuator;
    EXPECT_NEAR(res.table.Column("f_z_sim")[n - 2], kGravity * (1.0 - std::cos(theta)), 1e-6);
    // The small-angle tilt falls short of the aircraft's 0.6 f_x by g (theta - sin theta).
    EXPECT_NEAR(res.table.Column("f_x_sim")[n - 2], 0.6 * fx, kGravity * std::pow(theta, 3) / 6 + 1e-6);
  }
}

// ---- rate independence --------------------------------------------------------

// A smooth 6-axis motion (sum of sines), total convention.
MotionSeries Smooth(double rate, double seconds) {
  MotionSeries m;
  m.declared = SpecificForce::kTotal;
  const auto n = static_cast<size_t>(std::llround(seconds * rate)) + 1;
  for (size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    m.t.push_back(t);
    m.fx.push_back(0.4 * std::sin(0.7 * t) + 0.1 * std::sin(2.3 * t + 1));
    m.fy.push_back(0.5 * std::sin(1.1 * t + 0.5));
    m.fz.push_back(-kGravity + 0.6 * std::sin(1.7 * t + 2));
    m.p.push_back(0.08 * std::sin(0.9 * t) + 0.03 * std::sin(3.1 * t));
    m.q.push_back(0.05 * std::sin(1.3 * t + 1));
    m.r.push_back(0.04 * std::sin(0.5 * t + 2));
  }
  return m;
}

MotionSeries ResampleLinear(const MotionSeries& a, double rate) {
  MotionSeries b;
  b.declared = a.declared;
  const double dt_in = a.t[1] - a.t[0];
  const auto n = static_cast<size_t>(std::floor((a.t.back() - a.t[0]) * rate + 1e-9)) + 1;
  const std::vector<double>* src[] = {&a.fx, &a.fy, &a.fz, &a.p, &a.q, &a.r};
  std::vector<double>* dst[] = {&b.fx, &b.fy, &b.fz, &b.p, &b.q, &b.r};
  for (size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / rate;
    b.t.push_back(t);
    const double s = static_cast<double>(k) / rate / dt_in;
    const auto j = std::min(static_cast<size_t>(std::floor(s + 1e-9)), a.t.size() - 2);
    const double f = std::max(0.0, s - static_cast<double>(j));
    for (int c = 0; c < 6; ++c)
      dst[c]->push_back(f < 1e-9 ? (*src[c])[j] : (*src[c])[j] + f * ((*src[c])[j + 1] - (*src[c])[j]));
  }
  return b;
}

// The same motion cued at 120 Hz (the file's rate) and from its 100 Hz
// resampling: at the common instants t = 0.05 j the pose agrees within
// kRatePose. Both runs are exact for their piecewise-linear inputs, which
// differ by at most |u''| (dt_120^2 + dt_100^2)/8 (6e-5 m/s^2 here), so the
// pose differs by about that through the channels' integral of |h|.
constexpr double kRatePoseM = 2e-5;    // m
constexpr double kRatePoseDeg = 5e-4;  // deg
constexpr double kRateCue = 1e-3;      // m/s^2 and deg/s, the simulator side from 1 s on (measured 2.6e-4)
TEST(RateTest, OneTwentyHertzAndItsHundredHertzResamplingAgree) {
  const auto a = Smooth(120.0, 60.0);
  const auto b = ResampleLinear(a, 100.0);
  const auto chain = config::LoadChainSpec(Config("washout/classical.yaml"));
  CueOptions opt;
  const auto ra = Cue(a, chain, Platform(), opt);
  const auto rb = Cue(b, chain, Platform(), opt);
  EXPECT_DOUBLE_EQ(ra.rate_hz, 120.0);
  EXPECT_DOUBLE_EQ(rb.rate_hz, 100.0);
  ASSERT_EQ(ra.limited_ticks + rb.limited_ticks, 0);
  // Every limit idle: a rate limit's kinks fall differently on two grids and
  // their second differences differ by up to ~0.04 m/s^2 (measured with the
  // tilt rate limit active), which is the sampling of a nonlinearity, not of
  // the chain.
  ASSERT_EQ(ra.washout_limited_ticks + rb.washout_limited_ticks, 0);
  double pose_m = 0, pose_deg = 0, cue = 0, moved = 0;
  for (size_t j = 1; 6 * j + 1 < ra.table.rows() && 5 * j + 1 < rb.table.rows(); ++j) {
    const size_t ka = 6 * j, kb = 5 * j;
    ASSERT_NEAR(ra.table.Column("t")[ka], rb.table.Column("t")[kb], 1e-12);
    for (const char* c : {"x", "y", "z"}) {
      pose_m = std::max(pose_m, std::abs(ra.table.Column(c)[ka] - rb.table.Column(c)[kb]));
      moved = std::max(moved, std::abs(ra.table.Column(c)[ka]));
    }
    for (const char* c : {"roll", "pitch", "yaw"})
      pose_deg = std::max(pose_deg, std::abs(ra.table.Column(c)[ka] - rb.table.Column(c)[kb]));
    // The motion starts with a step from rest (fx(0) != 0): the differences
    // of the first ticks see that kink on two grids; compared from 1 s on.
    if (ra.table.Column("t")[ka] >= 1.0)
      for (const char* c : {"f_x_sim", "f_y_sim", "f_z_sim", "p_sim", "q_sim", "r_sim"})
        cue = std::max(cue, std::abs(ra.table.Column(c)[ka] - rb.table.Column(c)[kb]));
  }
  EXPECT_GT(moved, 0.02);  // the platform moved (m)
  EXPECT_LE(pose_m, kRatePoseM);
  EXPECT_LE(pose_deg, kRatePoseDeg);
  EXPECT_LE(cue, kRateCue);
  RecordProperty("pose_m", std::to_string(pose_m));
  RecordProperty("pose_deg", std::to_string(pose_deg));
  RecordProperty("cue", std::to_string(cue));
  std::printf("rate: max pose difference %.3g m, %.3g deg; cue %.3g\n", pose_m, pose_deg, cue);

  // --rate 100 on the 120 Hz motion is the same linear resampling (to the
  // rounding of the interpolation weights).
  opt.rate_hz = 100.0;
  const auto rc = Cue(a, chain, Platform(), opt);
  ASSERT_EQ(rc.table.rows(), rb.table.rows());
  for (size_t c = 1; c < rc.table.names.size(); ++c)
    for (size_t k = 0; k < rc.table.rows(); ++k)
      ASSERT_NEAR(rc.table.columns[c][k], rb.table.columns[c][k], 1e-9) << rc.table.names[c] << " " << k;
}

// total and incremental describe the same motion: same cue (fz + g rounds).
TEST(ConventionTest, TotalAndIncrementalGiveTheSameCue) {
  const auto a = Smooth(100.0, 20.0);
  MotionSeries b = a;
  b.declared = SpecificForce::kIncremental;
  for (auto& v : b.fz) v += kGravity;
  const auto chain = config::LoadChainSpec(Config("washout/classical.yaml"));
  const auto ra = Cue(a, chain, Platform()), rb = Cue(b, chain, Platform());
  for (const char* c : {"x", "y", "z", "roll", "pitch", "yaw", "l1", "f_z_sim", "fz_perc", "f_z_sim_perc"})
    for (size_t k = 0; k < ra.table.rows(); ++k)
      ASSERT_NEAR(ra.table.Column(c)[k], rb.table.Column(c)[k], 1e-9) << c << " " << k;
  // The fz column stays in the file's convention.
  EXPECT_NEAR(ra.table.Column("fz")[0], a.fz[0], 0.0);
  EXPECT_NEAR(rb.table.Column("fz")[0], b.fz[0], 0.0);
}

TEST(ConventionTest, IncrementalWithGravityIsRefused) {
  auto a = Smooth(100.0, 3.0);
  a.declared = SpecificForce::kIncremental;
  a.source = "flight.csv";
  try {
    Cue(a, config::LoadChainSpec(Config("washout/classical.yaml")), Platform());
    FAIL() << "accepted";
  } catch (const InputError& e) {
    char want[160];
    double mean = 0.0;
    for (size_t k = 0; k < 100; ++k) mean += a.fz[k];  // t - t0 < 1 s
    std::snprintf(want, sizeof want,
                  "flight.csv: fz looks like it includes gravity (mean %.2f m/s^2 over the first 1 s): pass "
                  "--specific-force total",
                  mean / 100.0);
    EXPECT_EQ(std::string(e.what()), want);
  }
}

// Metrics against their definitions on the table's own columns.
TEST(MetricsTest, RmsAndCorrelationFromTheColumns) {
  const auto a = Smooth(100.0, 30.0);
  const auto res = Cue(a, config::LoadChainSpec(Config("washout/classical.yaml")), Platform());
  const auto& ac = res.table.Column("q");
  const auto& sm = res.table.Column("q_sim");
  double sd = 0, ma = 0, ms = 0;
  const size_t n = ac.size();
  for (size_t k = 0; k < n; ++k) ma += ac[k] / n, ms += sm[k] * kDegToRad / n;
  double saa = 0, sss = 0, sas = 0;
  for (size_t k = 0; k < n; ++k) {
    const double d = sm[k] * kDegToRad - ac[k];
    sd += d * d;
    saa += (ac[k] - ma) * (ac[k] - ma);
    sss += (sm[k] * kDegToRad - ms) * (sm[k] * kDegToRad - ms);
    sas += (ac[k] - ma) * (sm[k] * kDegToRad - ms);
  }
  EXPECT_NEAR(res.axes[4].rms_difference, std::sqrt(sd / n), 1e-12);
  EXPECT_NEAR(res.axes[4].correlation, sas / std::sqrt(saa * sss), 1e-9);
  EXPECT_GT(res.axes[4].correlation, 0.3);  // the pitch cue follows the aircraft
  // Stroke used: the largest leg excursion over its span.
  const auto& l1 = res.table.Column("l1");
  double used = 0.0;
  for (double l : l1)
    used = std::max(used, l >= res.neutral_legs[0] ? (l - res.neutral_legs[0]) / (res.leg_max - res.neutral_legs[0])
                                                   : (res.neutral_legs[0] - l) / (res.neutral_legs[0] - res.leg_min));
  EXPECT_DOUBLE_EQ(res.stroke_used[0], used);
  EXPECT_GT(used, 0.0);
}

// The aircraft side is moved to the pilot reference point: with the pilot
// 2 m ahead of the c.g. and a steady yaw rate r, f_ref = w x (w x r_a) =
// (-2 r^2, 0, 0); its perceived value settles at the otolith's DC gain k
// times that (Telban & Cardullo: k = 0.4), and the chain cues it.
TEST(MetricsTest, AircraftSideAtThePilotReferencePoint) {
  auto chain = config::LoadChainSpec(Config("washout/classical.yaml"));
  chain.aircraft_point = Eigen::Vector3d(2.0, 0.0, 0.0);
  const double r = 0.1;
  MotionSeries m;
  m.declared = SpecificForce::kIncremental;
  for (int k = 0; k <= 12000; ++k) {  // 120 s: the otolith's 5 s lag settles
    m.t.push_back(k * kDt);
    m.r.push_back(r);
  }
  for (auto* v : {&m.fx, &m.fy, &m.fz, &m.p, &m.q}) v->assign(m.t.size(), 0.0);
  const auto res = Cue(m, chain, Platform());
  const double want = -2.0 * r * r;
  EXPECT_NEAR(res.table.Column("fx_perc").back(), 0.4 * want, 1e-9);
  EXPECT_NEAR(res.table.Column("fx").back(), 0.0, 0.0);  // the file's column is as given
  // The chain cues f_ref too: its tilt settles at theta_t = 0.6 f_ref / g. The
  // yaw rate couples through the Euler-rate transform: phi_dot = r_s tan(theta)
  // rolls the cabin to phi = r_s tan(theta)/w_roll (the roll high-pass and
  // integrator), and theta_dot = -r_s sin(phi) adds -r_s sin(phi)/w_pitch to
  // the pitch (w_roll = w_pitch = 1 rad/s, r_s = 0.6 r).
  const double theta_t = 0.6 * want * 0.10197162, rs = 0.6 * r;
  // (the steady state is the fixed point theta = theta_t - r_s sin(r_s tan theta))
  double theta = theta_t;
  for (int i = 0; i < 5; ++i) theta = theta_t - rs * std::sin(rs * std::tan(theta) / 1.0) / 1.0;
  const double phi = rs * std::tan(theta) / 1.0;
  const double pitch = res.table.Column("pitch").back() * kDegToRad;
  EXPECT_NEAR(pitch, theta, 1e-7);
  EXPECT_GT(std::abs(pitch - theta_t), 1e-6);  // the coupling is there and the check sees it
  EXPECT_NEAR(res.table.Column("roll").back() * kDegToRad, phi, 1e-8);
  EXPECT_NEAR(res.table.Column("f_x_sim")[res.table.rows() - 2], kGravity * std::sin(pitch), 1e-6);
}

// Violent motion: the limiter acts, and what the table says agrees with the
// counts; the legs never leave their range (the platform's guarantee).
TEST(MetricsTest, ViolentMotionIsLimitedAndCounted) {
  MotionSeries m;
  m.declared = SpecificForce::kIncremental;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * kDt;
    m.t.push_back(t);
    m.fx.push_back(25.0 * std::sin(1.5 * t));  // beyond the chain's 10 m/s^2 input limit after scaling
    m.fy.push_back(8.0 * std::sin(0.9 * t));
    m.fz.push_back(0.0);
    m.p.push_back(0.8 * std::sin(1.2 * t));
    m.q.push_back(0.0);
    m.r.push_back(0.0);
  }
  const auto res = Cue(m, config::LoadChainSpec(Config("washout/classical.yaml")), Platform());
  EXPECT_GT(res.limited_ticks, 0);
  EXPECT_GT(res.washout_limited_ticks, 0);
  const auto& lim = res.table.Column("limited");
  EXPECT_EQ(static_cast<int64_t>(std::count(lim.begin(), lim.end(), 1.0)), res.limited_ticks);
  for (int i = 0; i < 6; ++i) {
    EXPECT_LE(res.stroke_used[static_cast<size_t>(i)], 1.0);
    EXPECT_LE(res.peak_leg_speed[static_cast<size_t>(i)], res.leg_speed_max * (1 + 1e-9));
    for (double l : res.table.Column("l" + std::to_string(i + 1))) {
      ASSERT_GE(l, res.leg_min);
      ASSERT_LE(l, res.leg_max);
    }
  }
}

}  // namespace
}  // namespace cybercue::cueing
