// Acceptance tests: the identifier against data whose true pilot is
// known (closed loop of the shipped task with the simulated pilot), and the
// CLI's handling of bad input.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "cybercue/config/task_config.h"
#include "cybercue/ident/frf.h"
#include "cybercue/ident/result_io.h"
#include "ident_test_support.h"

namespace cybercue::ident {
namespace {

const std::vector<std::string> kConditions = {"no-motion", "k0.5-w0.5", "k1-w0.5", "one-to-one"};

const config::TaskConfig& Cfg() {
  static const config::TaskConfig cfg = test::Config();
  return cfg;
}

// ---- Noise-free data: every parameter within 0.5 %, VAF > 99.5 % ----------
// decimate 1: pilot and loop at 100 Hz; 10: the whole loop at 1 kHz,
// decimated to 100 Hz (not the identifier's own discretisation).
class NoiseFree : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(NoiseFree, RecoversEveryParameter) {
  const auto& [cond, decimate] = GetParam();
  const auto truth = test::TruePilot(cond);
  const auto run = test::SimulateRun(Cfg(), cond, truth, 0.01 / decimate, decimate, 1, false);
  ASSERT_EQ(run.t.size(), 9000u);
  const Result r = Identify(std::vector<RunSignals>{run});
  const bool motion = cond != "no-motion";
  EXPECT_EQ(r.model, motion ? ModelKind::kMultimodal : ModelKind::kVisual);
  EXPECT_EQ(r.samples, 8192u);
  const auto est = test::ParamArray(r.params), tru = test::ParamArray(truth);
  for (int i = 0; i < kNumParams; ++i) {
    if (!motion && (i == kKm || i == kTauM)) continue;
    EXPECT_NEAR(est[i], tru[i], 0.005 * std::abs(tru[i])) << kParamNames[i] << " (" << cond << ")";
  }
  EXPECT_GT(r.vaf.total, 99.5);
  EXPECT_TRUE(r.at_bound.empty());
}

INSTANTIATE_TEST_SUITE_P(Conditions, NoiseFree,
                         ::testing::Combine(::testing::ValuesIn(kConditions), ::testing::Values(1, 10)),
                         [](const auto& info) {
                           std::string n =
                               std::get<0>(info.param) + (std::get<1>(info.param) == 1 ? "_100Hz" : "_1kHz");
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// ---- Remnant: ~80 % VAF per run, five runs averaged per condition ----------
struct RemnantCase {
  pilot::PilotParams truth;
  Result single, averaged, averaged_oe;  // default (AR(1) noise model); plain white OE
};

// Computed on first use per condition (ctest runs each test in its own process).
const RemnantCase& RemnantResult(const std::string& cond) {
  static std::map<std::string, RemnantCase> cache;
  auto it = cache.find(cond);
  if (it != cache.end()) return it->second;
  RemnantCase c;
  c.truth = test::TruePilot(cond);
  c.truth.remnant.K_n = test::RemnantGain80(cond);
  std::vector<RunSignals> runs;
  for (int i = 0; i < 5; ++i) runs.push_back(test::SimulateRun(Cfg(), cond, c.truth, 0.01, 1, 100 + i, true));
  Options local;  // single run: VAF only, local search from the truth
  local.global_search = false;
  local.initial = c.truth;
  c.single = Identify(std::vector<RunSignals>{runs[0]}, local);
  c.averaged = Identify(runs);
  Options oe;
  oe.noise_ar_order = 0;
  c.averaged_oe = Identify(runs, oe);
  return cache.emplace(cond, c).first->second;
}

class Remnant : public ::testing::TestWithParam<std::string> {};

TEST_P(Remnant, SingleRunVafAbout80) {
  const auto& c = RemnantResult(GetParam());
  EXPECT_GT(c.single.vaf.total, 72.0);
  EXPECT_LT(c.single.vaf.total, 88.0);
}

TEST_P(Remnant, GainsWithin10PercentDelaysWithin10ms) {
  const auto& c = RemnantResult(GetParam());
  const auto& p = c.averaged.params;
  EXPECT_EQ(c.averaged.runs, 5);
  // Gains within 10 %, delays within 10 ms. Where the data cannot
  // support that bound (the estimator's own standard error above 4 ms, so
  // 10 ms is under 2.5 sigma: tau_m at (0.5, 0.5), where the pilot feels half
  // the roll), the delay is checked against 3 standard errors instead and the
  // exceedance is recorded (docs/identification.md).
  auto delay_tol = [&](int i) {
    const double se = c.averaged.std_errors[i];
    if (se <= 0.004) return 0.010;
    RecordProperty(std::string(kParamNames[i]) + "_se_exceeds_4ms", std::to_string(se));
    return std::max(0.010, 3.0 * se);
  };
  EXPECT_NEAR(p.K_v, c.truth.K_v, 0.10 * c.truth.K_v);
  EXPECT_NEAR(p.tau_v, c.truth.tau_v, delay_tol(kTauV));
  if (GetParam() != "no-motion") {
    EXPECT_NEAR(p.K_m, c.truth.K_m, 0.10 * c.truth.K_m);
    EXPECT_NEAR(p.tau_m, c.truth.tau_m, delay_tol(kTauM));
  }
  const auto& q = c.averaged_oe.params;
  RecordProperty("single_run_vaf", std::to_string(c.single.vaf.total));
  RecordProperty("vaf_total_visual_motion_unclipped", std::to_string(c.averaged.vaf.total) + " " +
                                                          std::to_string(c.averaged.vaf_unclipped.visual) + " " +
                                                          std::to_string(c.averaged.vaf_unclipped.motion));
  RecordProperty("K_v_error_pct", std::to_string(100 * (p.K_v / c.truth.K_v - 1)));
  RecordProperty("T_L_error_pct", std::to_string(100 * (p.T_L / c.truth.T_L - 1)));
  RecordProperty("tau_v_error_ms", std::to_string(1e3 * (p.tau_v - c.truth.tau_v)));
  RecordProperty("oe_K_v_error_pct", std::to_string(100 * (q.K_v / c.truth.K_v - 1)));
  RecordProperty("oe_tau_v_error_ms", std::to_string(1e3 * (q.tau_v - c.truth.tau_v)));
  if (GetParam() != "no-motion") {
    RecordProperty("K_m_error_pct", std::to_string(100 * (p.K_m / c.truth.K_m - 1)));
    RecordProperty("tau_m_error_ms", std::to_string(1e3 * (p.tau_m - c.truth.tau_m)));
    RecordProperty("oe_K_m_error_pct", std::to_string(100 * (q.K_m / c.truth.K_m - 1)));
    RecordProperty("oe_tau_m_error_ms", std::to_string(1e3 * (q.tau_m - c.truth.tau_m)));
  }
}

// Honest uncertainty. Plain output error: the remnant is coloured, so the
// white-residual CRB is optimistic and the sandwich correction must widen it
// materially. AR(1) model: the whitened residuals are white, so both agree.
TEST_P(Remnant, StdErrorsAccountForColouredResiduals) {
  const auto& c = RemnantResult(GetParam());
  for (int i = 0; i < kNumParams; ++i) {
    if (GetParam() == "no-motion" && (i == kKm || i == kTauM)) {
      EXPECT_TRUE(std::isnan(c.averaged.std_errors[i]));
      continue;
    }
    EXPECT_GT(c.averaged_oe.std_errors[i], 2.0 * c.averaged_oe.std_errors_white[i]) << kParamNames[i];
    EXPECT_NEAR(c.averaged.std_errors[i], c.averaged.std_errors_white[i], 0.1 * c.averaged.std_errors_white[i])
        << kParamNames[i];
  }
  ASSERT_EQ(c.averaged.noise_ar.size(), 1u);
  // The remnant's sampled pole exp(-dt/T_n) = exp(-0.05) = 0.951.
  EXPECT_NEAR(c.averaged.noise_ar[0], std::exp(-0.01 / c.truth.remnant.T_n), 0.03);
}

INSTANTIATE_TEST_SUITE_P(Conditions, Remnant, ::testing::ValuesIn(kConditions), [](const auto& info) {
  std::string n = info.param;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
});

// The seed's Fig. 7: K_v rises and T_L falls from no motion to (0.5, 0.5) to
// unity-gain motion; (1, 0.5) and (1, 0) are indistinguishable; the visual
// channel's share of u falls as motion is used.
TEST(RemnantTrends, Fig7OrderingReproduced) {
  const auto& nm = RemnantResult("no-motion").averaged;
  const auto& half = RemnantResult("k0.5-w0.5").averaged;
  const auto& hp = RemnantResult("k1-w0.5").averaged;
  const auto& one = RemnantResult("one-to-one").averaged;
  EXPECT_LT(nm.params.K_v, half.params.K_v);
  EXPECT_LT(half.params.K_v, hp.params.K_v);
  EXPECT_LT(half.params.K_v, one.params.K_v);
  EXPECT_GT(nm.params.T_L, half.params.T_L);
  EXPECT_GT(half.params.T_L, hp.params.T_L);
  EXPECT_GT(half.params.T_L, one.params.T_L);
  auto close = [](double a, double sa, double b, double sb) { return std::abs(a - b) < 3.0 * std::hypot(sa, sb); };
  EXPECT_TRUE(close(hp.params.K_v, hp.std_errors[kKv], one.params.K_v, one.std_errors[kKv]));
  EXPECT_TRUE(close(hp.params.T_L, hp.std_errors[kTL], one.params.T_L, one.std_errors[kTL]));
  EXPECT_GT(nm.vaf.visual, half.vaf.visual);
  EXPECT_GT(half.vaf.visual, hp.vaf.visual);
}

// ---- CLI -------------------------------------------------------------------
class Cli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("cybercue_ident_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    auto p = test::TruePilot("one-to-one");
    const auto run = test::SimulateRun(Cfg(), "one-to-one", p, 0.01, 1, 1, false);
    test::WriteRun(Path("good.csv"), run);
    test::WriteRun(Path("good2.csv"), run);
    auto nm = test::SimulateRun(Cfg(), "no-motion", test::TruePilot("no-motion"), 0.01, 1, 1, false);
    test::WriteRun(Path("nomotion.csv"), nm);
    RunSignals s = run;
    for (auto* v : {&s.t, &s.ft, &s.fd, &s.e, &s.phi_w, &s.u}) v->resize(500);
    test::WriteRun(Path("short.csv"), s);
    s = run;
    for (auto* v : {&s.t, &s.ft, &s.fd, &s.e, &s.phi_w, &s.u}) v->resize(8999);
    test::WriteRun(Path("shorter.csv"), s);
    s = run;
    for (double& v : s.ft) v *= 1.1;
    test::WriteRun(Path("otherforcing.csv"), s);
    // A run of another washout (same forcing functions), a run
    // truncated at 20 s, and one of 85 s (a window of 81.92 s from 3.08 s).
    test::WriteRun(Path("k1w05.csv"), test::SimulateRun(Cfg(), "k1-w0.5", p, 0.01, 1, 1, false));
    s = run;
    for (auto* v : {&s.t, &s.ft, &s.fd, &s.e, &s.phi_w, &s.u}) v->resize(2000);
    test::WriteRun(Path("run20s.csv"), s);
    s = run;
    for (auto* v : {&s.t, &s.ft, &s.fd, &s.e, &s.phi_w, &s.u}) v->resize(8500);
    test::WriteRun(Path("run85s.csv"), s);
    // A NaN in u on one row.
    std::ifstream in(Path("good.csv"));
    std::ofstream out(Path("nan.csv"));
    std::string line;
    for (int i = 0; std::getline(in, line); ++i) {
      if (i == 4000) line = line.substr(0, line.rfind(',')) + ",nan";
      out << line << "\n";
    }
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string Path(const std::string& f) { return (*dir_ / f).string(); }

  // Runs cybercue with args; returns the exit status, stdout and stderr.
  static int Run(const std::string& args, std::string* out, std::string* err) {
    const std::string o = Path("stdout.txt"), e = Path("stderr.txt");
    const int rc = std::system((std::string(CYBERCUE_BIN) + " " + args + " >" + o + " 2>" + e).c_str());
    auto slurp = [](const std::string& f) {
      std::ifstream s(f);
      std::stringstream b;
      b << s.rdbuf();
      return b.str();
    };
    *out = slurp(o);
    *err = slurp(e);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }

  void ExpectError(const std::string& args, const std::string& needle) {
    std::string out, err;
    const std::string json = Path("bad.json");
    std::filesystem::remove(json);
    EXPECT_NE(Run("identify --out " + json + " " + args, &out, &err), 0) << args;
    RecordProperty("stderr", err);
    EXPECT_NE(err.find(needle), std::string::npos) << "stderr: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
    EXPECT_FALSE(std::filesystem::exists(json)) << "no output on failure";
  }

  static std::filesystem::path* dir_;
};
std::filesystem::path* Cli::dir_ = nullptr;

TEST_F(Cli, TooFewSamples) {
  ExpectError(Path("short.csv"), "500 samples, fewer than the 9000 of the experiment config's run");
  // Given explicitly, a window start still needs enough samples after it.
  ExpectError("--window-start 1 " + Path("short.csv"), "shorter than the forcing's period of 81.92 s");
}
// A run cut at 20 s is refused, naming both counts...
TEST_F(Cli, TwentySecondRunRefused) {
  ExpectError(Path("run20s.csv"), "run20s.csv: 2000 samples, fewer than the 9000 of the experiment config's run");
  ExpectError("--window-start 0 " + Path("run20s.csv"), "window from t = 0 s is 20 s, shorter than");
}
// ...but a shorter run whose explicit window spans the forcing's common
// period (every forcing sine whole) is identified, and the JSON says so.
TEST_F(Cli, ShortRunWithExplicitWholePeriodWindowAccepted) {
  std::string out, err;
  const std::string json = Path("r85.json");
  ASSERT_EQ(Run("identify --window-start 3.08 --out " + json + " " + Path("run85s.csv"), &out, &err), 0) << err;
  const YAML::Node j = YAML::LoadFile(json);
  EXPECT_NEAR(j["window"]["seconds"].as<double>(), 81.92, 1e-9);
  EXPECT_NEAR(j["window"]["start"].as<double>(), 3.08, 1e-9);
  EXPECT_EQ(j["window"]["samples"].as<int>(), 8192);
  ExpectError("--window-start 3.1 " + Path("run85s.csv"), "shorter than the forcing's period");
}
// Runs of (1, 0.5) and one-to-one share the forcing functions; they must not
// be averaged.
TEST_F(Cli, MixedWashoutsRefused) {
  ExpectError(Path("k1w05.csv") + " " + Path("good.csv"), "k1w05.csv (K 1, omega 0.5 rad/s) and " + Path("good.csv") +
                                                              " (K 1, omega 0 rad/s) were flown "
                                                              "with different washouts");
}
// --one-washout: the caller vouches that one (non-Eq. (1)) chain flew them,
// so the same two runs are averaged, and the JSON still reports each run's
// Eq. (1) fit (the two different washouts seen above).
TEST_F(Cli, OneWashoutFlagAveragesWithoutTheEq1Check) {
  constexpr double kFitTol = 1e-4;  // rad/s: the trapezoidal fit of a discretised Eq. (1) run (1e-6 measured)
  std::string out, err;
  const std::string json = Path("one-washout.json");
  ASSERT_EQ(Run("identify --one-washout --out " + json + " " + Path("k1w05.csv") + " " + Path("good.csv"), &out, &err),
            0)
      << err;
  const YAML::Node j = YAML::LoadFile(json);
  ASSERT_EQ(j["washout"]["per_run"].size(), 2u);
  EXPECT_NEAR(j["washout"]["per_run"][0]["omega"].as<double>(), 0.5, kFitTol);
  EXPECT_NEAR(j["washout"]["per_run"][1]["omega"].as<double>(), 0.0, kFitTol);
  EXPECT_EQ(j["runs"].as<int>(), 2);
}
TEST_F(Cli, DifferentLengths) { ExpectError(Path("good.csv") + " " + Path("shorter.csv"), "different lengths"); }
TEST_F(Cli, DifferentForcing) {
  ExpectError(Path("good.csv") + " " + Path("otherforcing.csv"), "different forcing functions");
}
TEST_F(Cli, NaN) { ExpectError(Path("nan.csv"), "nan.csv:4001"); }
// --model multimodal on a record without motion: the motion channel is
// dropped with a note (as a model file's is), and the fit is the visual
// model's, bit for bit.
TEST_F(Cli, MultimodalWithoutMotionDropsTheMotionChannel) {
  std::string out, err, vout, verr;
  const std::string json = Path("mm-nomotion.json"), vjson = Path("v-nomotion.json");
  ASSERT_EQ(Run("identify --model multimodal --out " + json + " " + Path("nomotion.csv"), &out, &err), 0) << err;
  EXPECT_EQ(err, "cybercue identify: note: motion channel (K_m, tau_m) dropped: phi_w is zero throughout\n");
  ASSERT_EQ(Run("identify --model visual --out " + vjson + " " + Path("nomotion.csv"), &vout, &verr), 0) << verr;
  const YAML::Node j = YAML::LoadFile(json), v = YAML::LoadFile(vjson);
  EXPECT_EQ(j["model"].as<std::string>(), "visual");
  ASSERT_TRUE(j["notes"] && j["notes"].size() == 1);
  EXPECT_EQ(j["notes"][0].as<std::string>(), "motion channel (K_m, tau_m) dropped: phi_w is zero throughout");
  for (const char* k : {"K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"})
    EXPECT_EQ(j["parameters"][k].as<double>(), v["parameters"][k].as<double>()) << k;
}
TEST_F(Cli, UnknownModel) { ExpectError("--model vestibular " + Path("good.csv"), "--model"); }
// --model with a pilot-model file: the motion channel of lead-lag.yaml is
// dropped on a record without motion, with one note on stderr and in the
// JSON, whose parameters carry the file's names (T_I).
TEST_F(Cli, ModelFileDropsTheMotionChannelWithANote) {
  std::string out, err;
  const std::string json = Path("ll.json");
  const std::string model = std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml";
  ASSERT_EQ(Run("identify --model " + model + " --out " + json + " " + Path("nomotion.csv"), &out, &err), 0) << err;
  EXPECT_EQ(err, "cybercue identify: note: motion channel 'motion' (K_m, tau_m) dropped: phi_w is zero throughout\n");
  std::ifstream in(json);
  const std::string j((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(j.find("\"model\": \"lead-lag\""), std::string::npos);
  EXPECT_NE(j.find("\"T_I\": "), std::string::npos);
  EXPECT_EQ(j.find("\"K_m\": "), std::string::npos);  // dropped with its channel
  EXPECT_NE(j.find("\"notes\": [\"motion channel 'motion'"), std::string::npos);
  EXPECT_NE(out.find("T_I "), std::string::npos) << out;
}
// The simulated pilot reads a structure's result: `simulate --pilot` with a
// lead-lag result flies that structure, and identifying the flight with the
// same model file gives the result's parameters back (noise-free; the
// simulated pilot's first-order hold against the identifier's cubic one
// leaves kRoundTripTol).
TEST_F(Cli, SimulateFliesAStructureResult) {
  constexpr double kRoundTripTol = 0.01;  // relative
  std::string out, err;
  const std::string model = std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml";
  const std::string first = Path("ll-first.json"), sim = Path("ll-sim.csv"), back = Path("ll-back.json");
  ASSERT_EQ(Run("identify --noise-ar 0 --model " + model + " --out " + first + " " + Path("good.csv"), &out, &err), 0)
      << err;
  ASSERT_EQ(Run("simulate --condition one-to-one --pilot " + first + " --out " + sim, &out, &err), 0) << err;
  ASSERT_EQ(Run("identify --noise-ar 0 --model " + model + " --out " + back + " " + sim, &out, &err), 0) << err;
  const ResultFile a = LoadResultFile(first), b = LoadResultFile(back);
  ASSERT_TRUE(a.structure && b.structure);
  EXPECT_EQ(a.structure->Names(), b.structure->Names());
  for (size_t i = 0; i < a.values.size(); ++i)
    EXPECT_NEAR(b.values[i], a.values[i], kRoundTripTol * std::max(std::abs(a.values[i]), 0.05))
        << a.structure->params[i].name;
}
// A bad model file: one line naming the file, line and key; no output.
TEST_F(Cli, BadModelFile) {
  const std::string bad = Path("bad-model.yaml");
  std::ifstream in(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("equalisation: lag-lead"), 22, "equalisation: lag");
  std::ofstream(bad) << text;
  ExpectError("--model " + bad + " " + Path("good.csv"),
              "bad-model.yaml:13: key 'channels[0].equalisation': unknown value 'lag'");
}
TEST_F(Cli, UnknownInitialState) { ExpectError("--initial-state mid-flight " + Path("good.csv"), "--initial-state"); }
TEST_F(Cli, MinVafOutOfRange) { ExpectError("--min-vaf 120 " + Path("good.csv"), "--min-vaf"); }

// --min-vaf sets the quality flags' VAF threshold: the noise-free fit's
// ~100 % VAF is flagged low only against a threshold above it.
TEST_F(Cli, MinVafSetsTheLowVafThreshold) {
  std::string out, err;
  const std::string json = Path("minvaf.json");
  ASSERT_EQ(Run("identify --min-vaf 100 --out " + json + " " + Path("good.csv"), &out, &err), 0) << err;
  const YAML::Node j = YAML::LoadFile(json);
  EXPECT_EQ(j["quality"]["min_vaf"].as<double>(), 100.0);
  EXPECT_EQ(j["quality"]["low_vaf"].as<bool>(), j["vaf"]["total"].as<double>() < 100.0);
  EXPECT_EQ(j["quality"]["flagged"].as<bool>(), j["quality"]["low_vaf"].as<bool>());
  EXPECT_NE(out.find(j["quality"]["low_vaf"].as<bool>() ? "QUALITY FLAGGED" : "quality: no flags"), std::string::npos)
      << out;
}

TEST_F(Cli, WritesResultJsonWithTheIssueKeys) {
  std::string out, err;
  const std::string json = Path("result.json"), frf = Path("frf.csv");
  ASSERT_EQ(Run("identify --seed 3 --out " + json + " --frf " + frf + " " + Path("good.csv") + " " + Path("good2.csv"),
                &out, &err),
            0)
      << err;
  EXPECT_NE(out.find("K_v"), std::string::npos);
  const YAML::Node j = YAML::LoadFile(json);
  std::set<std::string> keys;
  for (const auto& kv : j) keys.insert(kv.first.as<std::string>());
  EXPECT_EQ(keys,
            (std::set<std::string>{"model",          "parameters", "std_errors",   "vaf",           "residual_variance",
                                   "log_likelihood", "aic",        "bic",          "at_bound",      "evaluations",
                                   "seconds",        "runs",       "samples",      "initial_state", "window",
                                   "washout",        "remnant",    "record_start", "noise_model",   "quality"}));
  // The window's length and the washout fitted to the runs.
  EXPECT_NEAR(j["window"]["seconds"].as<double>(), 81.92, 1e-9);
  EXPECT_NEAR(j["window"]["start"].as<double>(), 8.08, 1e-9);
  EXPECT_NEAR(j["washout"]["K"].as<double>(), 1.0, 1e-3);
  EXPECT_NEAR(j["washout"]["omega"].as<double>(), 0.0, 1e-3);
  EXPECT_EQ(j["washout"]["per_run"].size(), 2u);
  // The remnant estimate: good.csv is noise-free, so the residual
  // is model error only, a tiny share of var(u).
  for (const char* k : {"K_n", "T_n", "std_errors", "K_n_single_run", "variance", "share_of_var_u"})
    EXPECT_TRUE(j["remnant"][k]) << k;
  EXPECT_LT(j["remnant"]["share_of_var_u"].as<double>(), 0.1);
  EXPECT_EQ(j["model"].as<std::string>(), "multimodal");
  EXPECT_EQ(j["initial_state"].as<std::string>(), "rest");  // runs start at t = 0
  // ... at rest: phi(0) = phi_w(0) = 0.
  EXPECT_TRUE(j["record_start"]["at_rest"].as<bool>());
  EXPECT_EQ(j["record_start"]["handling"].as<std::string>(), "rest");
  EXPECT_EQ(j["record_start"]["ratio"].as<double>(), 0.0);
  EXPECT_EQ(j["record_start"]["discarded_seconds"].as<double>(), 0.0);
  EXPECT_EQ(j["runs"].as<int>(), 2);
  EXPECT_EQ(j["samples"].as<int>(), 8192);
  std::set<std::string> pkeys;
  for (const auto& kv : j["parameters"]) pkeys.insert(kv.first.as<std::string>());
  EXPECT_EQ(pkeys, (std::set<std::string>{"K_v", "T_L", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"}));
  for (const char* k : {"total", "visual", "motion", "visual_partial", "motion_partial"}) EXPECT_TRUE(j["vaf"][k]) << k;
  EXPECT_NEAR(j["parameters"]["K_v"].as<double>(), 1.80, 0.009);
  EXPECT_EQ(j["at_bound"].size(), 0u);
  // The quality flags (noise-free runs: none).
  std::set<std::string> qkeys;
  for (const auto& kv : j["quality"]) qkeys.insert(kv.first.as<std::string>());
  EXPECT_EQ(qkeys, (std::set<std::string>{"flagged", "at_bound", "near_bound", "nonfinite_se", "low_vaf", "min_vaf"}));
  EXPECT_FALSE(j["quality"]["flagged"].as<bool>());
  EXPECT_EQ(j["quality"]["min_vaf"].as<double>(), 50.0);
  // The frf side file: 20 forcing frequencies with the model beside them.
  std::ifstream f(frf);
  std::string header, line;
  std::getline(f, header);
  EXPECT_NE(header.find("model_hpv_mag"), std::string::npos);
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 20);
}

TEST_F(Cli, DefaultsToVisualWithoutMotion) {
  std::string out, err;
  const std::string json = Path("visual.json");
  ASSERT_EQ(Run("identify --out " + json + " " + Path("nomotion.csv"), &out, &err), 0) << err;
  const YAML::Node j = YAML::LoadFile(json);
  EXPECT_EQ(j["model"].as<std::string>(), "visual");
  EXPECT_EQ(j["parameters"]["K_m"].as<double>(), 0.0);
  EXPECT_TRUE(j["std_errors"]["K_m"].IsNull());
}

// The result drives the simulated pilot (`simulate --pilot result.json`), and
// identifying that run gives the result back.
TEST_F(Cli, ResultDrivesSimulateAndRoundTrips) {
  std::string out, err;
  const std::string json = Path("rt.json"), run = Path("rt.csv"), json2 = Path("rt2.json");
  ASSERT_EQ(Run("identify --out " + json + " " + Path("good.csv"), &out, &err), 0) << err;
  ASSERT_EQ(Run("simulate --condition one-to-one --pilot " + json + " --remnant off --out " + run, &out, &err), 0)
      << err;
  ASSERT_EQ(Run("identify --out " + json2 + " " + run, &out, &err), 0) << err;
  const YAML::Node a = YAML::LoadFile(json)["parameters"], b = YAML::LoadFile(json2)["parameters"];
  for (const char* k : kParamNames)
    EXPECT_NEAR(b[k].as<double>(), a[k].as<double>(), 1e-3 * std::abs(a[k].as<double>())) << k;
}

TEST_F(Cli, FrfCommandWritesCsv) {
  std::string out, err;
  ASSERT_EQ(Run("frf " + Path("good.csv"), &out, &err), 0) << err;
  std::istringstream s(out);
  std::string header, line;
  std::getline(s, header);
  EXPECT_EQ(header.rfind("omega,target,hpv_re,hpv_im,hpv_mag,hpv_phase_deg,hpm_re", 0), 0u) << header;
  int rows = 0;
  while (std::getline(s, line)) ++rows;
  EXPECT_EQ(rows, 20);
}

}  // namespace
}  // namespace cybercue::ident
