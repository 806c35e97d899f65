// Pilot-model files (config/model_file.h): the shipped files load to the
// structures they document, --model resolves built-ins and files, and every
// bad input is one InputError line naming the file, the line and the key.
#include <gtest/gtest.h>

#include <string>

#include "cybercue/config/model_file.h"
#include "cybercue/error.h"
#include "cybercue/ident/structure.h"

namespace cybercue::config {
namespace {

// A valid lag-lead visual channel with the seed's motion channel; each bad
// case edits one line of it.
const char* kGood = R"(name: test
neuromuscular:
  omega: {name: omega_nm, lo: 4.0, hi: 30.0, start: 10.0}
  zeta: {name: zeta_nm, lo: 0.02, hi: 1.5, start: 0.25}
channels:
  - name: visual
    input: error
    equalisation: lag-lead
    vestibular: none
    gain: {name: K_v, lo: 0.001, hi: 20.0, start: 1.5}
    lead: {name: T_L, lo: 0.0, hi: 5.0, start: 0.4}
    lag: {name: T_I, lo: 0.01, hi: 10.0, start: 1.0}
    delay: {name: tau_v, lo: 0.05, hi: 0.6, start: 0.28}
  - name: motion
    input: acceleration
    equalisation: gain
    vestibular: canals
    gain: {name: K_m, lo: 0.0, hi: 20.0, start: 0.0}
    delay: {name: tau_m, lo: 0.02, hi: 0.6, start: 0.18}
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(ModelFile, GoodFileLoads) {
  const pilot::ModelStructure m = ParseModelText(kGood, "good.yaml");
  EXPECT_EQ(m.name, "test");
  ASSERT_EQ(m.channels.size(), 2u);
  EXPECT_EQ(m.channels[0].equalisation, pilot::Equalisation::kLagLead);
  EXPECT_EQ(m.params[static_cast<size_t>(m.channels[0].lag)].name, "T_I");
  EXPECT_EQ(m.channels[1].vestibular, pilot::Vestibular::kCanals);
  EXPECT_EQ(m.Names(), (std::vector<std::string>{"K_v", "T_L", "T_I", "tau_v", "K_m", "tau_m", "omega_nm", "zeta_nm"}));
}

TEST(ModelFile, ShippedLeadLagIsTheDocumentedStructure) {
  const auto m = LoadModelFile(std::string(CYBERCUE_CONFIG_DIR) + "/models/lead-lag.yaml");
  ASSERT_EQ(m.channels.size(), 2u);
  const auto& v = m.channels[static_cast<size_t>(m.visual_channel())];
  EXPECT_EQ(v.equalisation, pilot::Equalisation::kLagLead);
  EXPECT_EQ(m.params[static_cast<size_t>(v.lag)].name, "T_I");
  // Its motion channel is the seed's: same blocks as the built-in multimodal.
  const auto b = ident::BuiltInStructure("multimodal");
  const auto& bm = b.channels[static_cast<size_t>(b.motion_channel())];
  const auto& mm = m.channels[static_cast<size_t>(m.motion_channel())];
  EXPECT_EQ(mm.input, bm.input);
  EXPECT_EQ(mm.equalisation, bm.equalisation);
  EXPECT_EQ(mm.vestibular, bm.vestibular);
}

TEST(ModelFile, ModelArgumentResolves) {
  EXPECT_EQ(ident::ResolveModel("visual").channels.size(), 1u);
  EXPECT_EQ(ident::ResolveModel("multimodal").channels.size(), 2u);
  try {
    ident::ResolveModel("/no/such/model.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--model: '/no/such/model.yaml'"), std::string::npos) << e.what();
  }
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* expect;  // the one-line message contains this
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadModelFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadModelFile, OneLineNamingFileLineAndKey) {
  const BadCase& c = GetParam();
  const std::string text = Replace(kGood, c.from, c.to);
  try {
    ParseModelText(text, "m.yaml");
    FAIL() << "accepted: " << c.name;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("m.yaml:", 0), 0u) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadModelFile,
    ::testing::Values(
        BadCase{"UnknownTopKey", "name: test\n", "name: test\nchanels: []\n", "m.yaml:2: key 'chanels': unknown key"},
        BadCase{"UnknownParamKey", "start: 1.0}", "start: 1.0, step: 1}",
                "m.yaml:12: key 'channels[0].lag.step': unknown key"},
        BadCase{"StartOutsideBounds", "start: 1.0}", "start: 11.0}", "m.yaml:12: key 'channels[0].lag.start'"},
        BadCase{"LoNotBelowHi", "lo: 0.01, hi: 10.0", "lo: 10.0, hi: 10.0",
                "m.yaml:12: key 'channels[0].lag.hi': must be greater"},
        BadCase{"LagNotPositive", "lo: 0.01, hi: 10.0", "lo: 0.0, hi: 10.0", "key 'channels[0].lag.lo'"},
        BadCase{"NegativeDelay", "lo: 0.05, hi: 0.6", "lo: -0.05, hi: 0.6", "key 'channels[0].delay.lo'"},
        BadCase{"UnknownEqualisation", "equalisation: lag-lead", "equalisation: lead-lag",
                "m.yaml:8: key 'channels[0].equalisation': unknown value 'lead-lag'"},
        BadCase{"UnknownInput", "input: acceleration", "input: jerk", "key 'channels[1].input': unknown value 'jerk'"},
        BadCase{"LagWithLead", "equalisation: lag-lead", "equalisation: lead",
                "m.yaml:12: key 'channels[0].lag': not used by equalisation lead"},
        BadCase{"MissingLag", "    lag: {name: T_I, lo: 0.01, hi: 10.0, start: 1.0}\n", "",
                "key 'channels[0].lag': missing required key"},
        BadCase{"DuplicateName", "name: T_I,", "name: T_L,",
                "key 'channels[0].lag.name': parameter name 'T_L' is used twice"},
        BadCase{"VestibularOnError", "vestibular: none", "vestibular: canals", "key 'channels[0].vestibular'"},
        BadCase{"Improper", "equalisation: gain\n    vestibular: canals", "equalisation: lead\n    vestibular: none",
                "key 'channels[1].lead': missing required key"},
        BadCase{"ImproperDoubleLead", "input: acceleration\n    equalisation: gain\n    vestibular: canals\n",
                "input: acceleration\n    equalisation: double-lead\n    vestibular: none\n"
                "    lead: {name: T_m1, lo: 0.0, hi: 1.0, start: 0.1}\n    lead2: {name: T_m2, lo: 0.0, hi: 1.0, "
                "start: 0.1}\n",
                "key 'channels[1].equalisation': double-lead on input acceleration with vestibular none is improper"},
        BadCase{"NegativeMotionGain", "name: K_m, lo: 0.0", "name: K_m, lo: -1.0",
                "key 'channels[1].gain': lo must be >= 0 for a motion channel"},
        BadCase{"SecondErrorChannel", "input: acceleration", "input: error",
                "key 'channels[1].input': a second channel"},
        BadCase{"NotANumber", "hi: 30.0", "hi: fast", "m.yaml:3: key 'neuromuscular.omega.hi': expected a number"}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cybercue::config
