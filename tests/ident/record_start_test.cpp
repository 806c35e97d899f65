// Records that do not start at rest (ident/identifier.h, CheckRecordStart and
// InitialState): a window cut from a longer run, as labs deliver their data,
// is detected, its transient discarded and the canals' slow state estimated,
// and the pilot is recovered within its standard errors; a record at rest is
// identified as before (from rest, nothing discarded).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cybercue/error.h"
#include "cybercue/ident/identifier.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

constexpr double kSeTol = 3.0;        // estimates within 3 standard errors of the truth
constexpr double kWindow = 81.92;     // s, the measurement window
constexpr double kCutVsFullSe = 1.5;  // cut vs whole-run estimate, in the cut's standard errors

// The last n samples of a run, time restarted at 0 (a lab's window-only file).
RunSignals Cut(const RunSignals& r, size_t n, double t0 = 0.0) {
  RunSignals c;
  c.name = r.name + "-cut";
  const size_t b = r.t.size() - n;
  auto tail = [&](const std::vector<double>& v) {
    return v.empty() ? v : std::vector<double>(v.begin() + static_cast<long>(b), v.end());
  };
  c.ft = tail(r.ft);
  c.fd = tail(r.fd);
  c.e = tail(r.e);
  c.phi_w = tail(r.phi_w);
  c.u = tail(r.u);
  c.phi = tail(r.phi);
  for (size_t k = 0; k < n; ++k) c.t.push_back(t0 + static_cast<double>(k) * 0.01);
  return c;
}

RunSignals NoisyRun(const std::string& condition, uint64_t seed) {
  pilot::PilotParams p = test::TruePilot(condition);
  p.remnant.K_n = test::RemnantGain80(condition);
  return test::SimulateRun(test::Config(), condition, p, 0.01, 1, seed, true);
}

Options WindowFromTheStart() {
  Options o;
  o.window_start = 0.0;
  return o;
}

void ExpectRecovered(const Result& r, const pilot::PilotParams& truth, const std::string& what) {
  const auto est = ToArray(r.params), tru = ToArray(truth);
  const ParamLayout lay(r.model == ModelKind::kMultimodal);
  for (int p : lay.free()) {
    const auto i = static_cast<size_t>(p);
    ASSERT_TRUE(std::isfinite(r.std_errors[i])) << what << " " << kParamNames[i];
    EXPECT_LE(std::abs(est[i] - tru[i]), kSeTol * r.std_errors[i])
        << what << " " << kParamNames[i] << " " << est[i] << " vs " << tru[i] << " +- " << r.std_errors[i];
  }
  EXPECT_FALSE(r.quality.flagged()) << what << ": " << r.quality.Reasons().front();
}

struct MidFlightCase {
  const char* condition;
  uint64_t seed;
};

void PrintTo(const MidFlightCase& c, std::ostream* os) { *os << c.condition << " seed " << c.seed; }

class MidFlight : public ::testing::TestWithParam<MidFlightCase> {};

// The last 81.92 s of a 90 s run, restarted at t = 0 and identified over the
// whole record (window start 0): not at rest, so the first 3 s are discarded
// and (with motion) the canal state estimated; the parameters come back
// within their standard errors and agree with the identification of the
// whole run flown from rest. (Without the handling, the AR(1) prewhitening
// read before the record and every standard error was NaN.)
TEST_P(MidFlight, CutWindowIsDetectedAndRecovered) {
  const auto& c = GetParam();
  const RunSignals full = NoisyRun(c.condition, c.seed);
  const size_t n = static_cast<size_t>(std::lround(kWindow / 0.01));
  const Result r = Identify({Cut(full, n)}, WindowFromTheStart());
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_GT(r.record_start.ratio, kRestRatio);
  EXPECT_EQ(r.record_start.initial_state, InitialState::kEstimate);
  EXPECT_EQ(r.record_start.handling, "transient_discarded");
  EXPECT_NEAR(r.record_start.discarded_seconds, kSettlingSeconds, 1e-9);
  EXPECT_EQ(r.canal_state_estimated, r.model == ModelKind::kMultimodal);
  EXPECT_EQ(r.samples, n - 300);
  EXPECT_NEAR(r.window_start, kSettlingSeconds, 1e-9);
  ExpectRecovered(r, test::TruePilot(c.condition), "cut");

  const Result ref = Identify({full}, {});  // the whole run, from rest, default window
  EXPECT_TRUE(ref.record_start.at_rest);
  const auto a = ToArray(r.params), b = ToArray(ref.params);
  const ParamLayout lay(r.model == ModelKind::kMultimodal);
  for (int p : lay.free()) EXPECT_LE(std::abs(a[p] - b[p]), kCutVsFullSe * r.std_errors[p]) << kParamNames[p];
}

INSTANTIATE_TEST_SUITE_P(Seeds, MidFlight,
                         ::testing::Values(MidFlightCase{"no-motion", 21}, MidFlightCase{"no-motion", 22},
                                           MidFlightCase{"no-motion", 23}, MidFlightCase{"k1-w0.5", 21},
                                           MidFlightCase{"k1-w0.5", 22}, MidFlightCase{"k1-w0.5", 23}),
                         [](const auto& info) {
                           std::string s = std::string(info.param.condition) + "_" + std::to_string(info.param.seed);
                           std::replace(s.begin(), s.end(), '-', '_');
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

// A run flown from rest and identified from its first sample: at rest, the
// model from rest, nothing discarded; the AR(1) prewhitening takes the
// signals as zero before the record (before: it read outside the record and
// every standard error was NaN).
TEST(RecordStart, AtRestWindowFromTheFirstSample) {
  const RunSignals run = NoisyRun("k1-w0.5", 24);
  const Result r = Identify({run}, WindowFromTheStart());
  EXPECT_TRUE(r.record_start.at_rest);
  EXPECT_EQ(r.record_start.ratio, 0.0);  // phi(0) = phi_w(0) = 0 exactly
  EXPECT_EQ(r.record_start.handling, "rest");
  EXPECT_EQ(r.samples, run.t.size());
  EXPECT_FALSE(r.canal_state_estimated);
  ExpectRecovered(r, test::TruePilot("k1-w0.5"), "at rest, window from 0");
}

// At rest under auto is the explicit rest path, bit for bit.
TEST(RecordStart, AtRestAutoIsRestBitForBit) {
  const Data d = PrepareData({NoisyRun("k0.5-w0.5", 25)}, {});
  Options rest;
  rest.initial_state = InitialState::kRest;
  const Result a = Identify(d, {}), b = Identify(d, rest);
  EXPECT_EQ(a.record_start.handling, "rest");
  EXPECT_EQ(ToArray(a.params), ToArray(b.params));
  EXPECT_EQ(a.std_errors, b.std_errors);
  EXPECT_EQ(a.residual_variance, b.residual_variance);
}

// The detector on windows cut at many points of a run: a start that is not
// at rest is found (none of these 24 cuts, 0.1 to 8 s into the run, is
// missed; see kRestRatio for the rate), and each run flown from rest is at
// rest.
TEST(RecordStart, DetectorOnManyCutPoints) {
  const RunSignals full = NoisyRun("k1-w0.5", 26);
  int missed = 0;
  for (int i = 0; i < 24; ++i) {
    const size_t n = full.t.size() - 10 - static_cast<size_t>(i) * 33;  // cut 0.1 .. 8 s into the run
    const Data d = PrepareData({Cut(full, n)}, WindowFromTheStart());
    if (CheckRecordStart(d).at_rest) ++missed;
  }
  EXPECT_EQ(missed, 0);
  for (const char* c : {"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"})
    EXPECT_TRUE(CheckRecordStart(PrepareData({NoisyRun(c, 27)}, {})).at_rest) << c;
  // Without phi and ft the test falls back to u; a record not at t = 0 is never at rest.
  RunSignals no_phi = Cut(full, 8192);
  no_phi.ft.clear();
  no_phi.fd.clear();
  no_phi.phi.clear();
  const RecordStart s = CheckRecordStart(PrepareData({no_phi}, WindowFromTheStart()));
  EXPECT_EQ(s.signal, "u and phi_w");
  Options late;
  late.window_start = 5.0;
  EXPECT_FALSE(CheckRecordStart(PrepareData({Cut(full, 8192, 5.0)}, late)).at_rest);
}

// A cropped record with enough run-in before the window: the fast modes
// settle there and nothing is discarded (the canal state is estimated).
TEST(RecordStart, CroppedRecordSettlesBeforeTheWindow) {
  const RunSignals full = NoisyRun("k1-w0.5", 28);
  Options o;
  o.window_start = 8.08;  // 5.08 s after the cut's first sample
  const Result r = Identify({Cut(full, 8700, 3.0)}, o);
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_EQ(r.record_start.handling, "settled_before_window");
  EXPECT_EQ(r.record_start.discarded_seconds, 0.0);
  EXPECT_TRUE(r.canal_state_estimated);
  EXPECT_EQ(r.samples, 8192u);
  ExpectRecovered(r, test::TruePilot("k1-w0.5"), "cropped");
}

// --initial-state rest on a record that is not at rest: the user's choice,
// stated; nothing is discarded.
TEST(RecordStart, ExplicitRestIsObeyed) {
  const RunSignals full = NoisyRun("no-motion", 29);
  Options o = WindowFromTheStart();
  o.initial_state = InitialState::kRest;
  const Result r = Identify({Cut(full, 8192)}, o);
  EXPECT_FALSE(r.record_start.at_rest);
  EXPECT_EQ(r.record_start.handling, "rest");
  EXPECT_NE(r.record_start.reason.find("--initial-state rest"), std::string::npos) << r.record_start.reason;
  EXPECT_EQ(r.samples, 8192u);
}

TEST(RecordStart, DiscardThatLeavesTooFewSamplesIsAnError) {
  const RunSignals full = NoisyRun("no-motion", 30);
  Options o = WindowFromTheStart();
  o.min_window_samples = 1024;
  try {
    Identify({Cut(full, 1100)}, o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not start at rest"), std::string::npos) << e.what();
  }
}

TEST(RecordStart, ParseInitialState) {
  EXPECT_EQ(ParseInitialState("auto"), InitialState::kAuto);
  EXPECT_EQ(ParseInitialState("rest"), InitialState::kRest);
  EXPECT_EQ(ParseInitialState("estimate"), InitialState::kEstimate);
  EXPECT_THROW(ParseInitialState("mid-flight"), InputError);
}

}  // namespace
}  // namespace cybercue::ident
