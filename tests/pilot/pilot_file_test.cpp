// Pilot files: the fixed key set, ranges and non-finite values, each error one
// line naming the file and the key; identifier-result JSON accepted.
#include <gtest/gtest.h>

#include <string>

#include "cybercue/config/pilot_file.h"
#include "cybercue/error.h"
#include "cybercue/pilot/simulated_pilot.h"

namespace cybercue::pilot {
namespace {

constexpr double kTol = 0.0;  // values are parsed, not computed: exact

const std::string kGood = R"(K_v: 1.8
T_L: 0.2
tau_v: 0.28
K_m: 2.0
tau_m: 0.18
omega_nm: 10.0
zeta_nm: 0.25
remnant:
  K_n: 0.01
  T_n: 0.2
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

// Expects an InputError whose single-line message contains every fragment.
void ExpectError(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    config::ParsePilotText(text, "pilot.yaml");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("pilot.yaml", 0), 0u) << msg;
    for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << msg << " lacks " << f;
  }
}

TEST(PilotFile, ParsesEveryField) {
  const PilotParams p = config::ParsePilotText(kGood, "pilot.yaml");
  EXPECT_NEAR(p.K_v, 1.8, kTol);
  EXPECT_NEAR(p.T_L, 0.2, kTol);
  EXPECT_NEAR(p.tau_v, 0.28, kTol);
  EXPECT_NEAR(p.K_m, 2.0, kTol);
  EXPECT_NEAR(p.tau_m, 0.18, kTol);
  EXPECT_NEAR(p.omega_nm, 10.0, kTol);
  EXPECT_NEAR(p.zeta_nm, 0.25, kTol);
  EXPECT_NEAR(p.remnant.K_n, 0.01, kTol);
  EXPECT_NEAR(p.remnant.T_n, 0.2, kTol);
}

TEST(PilotFile, UnknownKey) { ExpectError(kGood + "K_x: 1\n", {"pilot.yaml:11", "'K_x'", "unknown key"}); }

TEST(PilotFile, UnknownRemnantKey) {
  ExpectError(Replace(kGood, "  T_n: 0.2\n", "  T_n: 0.2\n  T_x: 1\n"), {"'remnant.T_x'", "unknown key"});
}

TEST(PilotFile, MissingKey) { ExpectError(Replace(kGood, "tau_m: 0.18\n", ""), {"'tau_m'", "missing"}); }

TEST(PilotFile, MissingRemnantKey) { ExpectError(Replace(kGood, "  K_n: 0.01\n", ""), {"'remnant.K_n'", "missing"}); }

TEST(PilotFile, WrongType) {
  ExpectError(Replace(kGood, "K_v: 1.8", "K_v: fast"), {"pilot.yaml:1", "'K_v'", "expected a number"});
  ExpectError(Replace(kGood, "K_v: 1.8", "K_v: [1, 2]"), {"'K_v'", "expected a number"});
  ExpectError(Replace(kGood, "remnant:\n  K_n: 0.01\n  T_n: 0.2\n", "remnant: 3\n"), {"'remnant'", "mapping"});
}

TEST(PilotFile, NonFinite) {
  ExpectError(Replace(kGood, "tau_v: 0.28", "tau_v: .nan"), {"pilot.yaml:3", "'tau_v'", "NaN"});
  ExpectError(Replace(kGood, "omega_nm: 10.0", "omega_nm: .inf"), {"'omega_nm'", "finite"});
  ExpectError(Replace(kGood, "  T_n: 0.2", "  T_n: -.inf"), {"'remnant.T_n'", "finite"});
}

TEST(PilotFile, OutOfRange) {
  ExpectError(Replace(kGood, "tau_v: 0.28", "tau_v: 280"), {"'tau_v'", "outside"});
  ExpectError(Replace(kGood, "K_v: 1.8", "K_v: 0"), {"'K_v'", "outside"});
  ExpectError(Replace(kGood, "zeta_nm: 0.25", "zeta_nm: -0.25"), {"'zeta_nm'", "outside"});
  ExpectError(Replace(kGood, "  T_n: 0.2", "  T_n: 0"), {"'remnant.T_n'", "outside"});
}

TEST(PilotFile, MissingFileNamesIt) {
  try {
    config::LoadPilotFile("/nonexistent/pilot.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/pilot.yaml"), std::string::npos);
  }
}

const std::string kResult = R"({"model": "fig4", "vaf": 0.81,
 "parameters": {"K_v": 1.7, "T_L": 0.25, "tau_v": 0.3, "K_m": 1.9, "tau_m": 0.17,
                "omega_nm": 11.0, "zeta_nm": 0.3},
 "std": {"K_v": 0.1}})";

TEST(PilotFile, IdentifierResultJson) {
  const PilotParams p = config::ParsePilotText(kResult, "result.json");
  EXPECT_NEAR(p.K_v, 1.7, kTol);
  EXPECT_NEAR(p.T_L, 0.25, kTol);
  EXPECT_NEAR(p.tau_v, 0.3, kTol);
  EXPECT_NEAR(p.K_m, 1.9, kTol);
  EXPECT_NEAR(p.tau_m, 0.17, kTol);
  EXPECT_NEAR(p.omega_nm, 11.0, kTol);
  EXPECT_NEAR(p.zeta_nm, 0.3, kTol);
  EXPECT_EQ(p.remnant.K_n, 0.0);  // remnant off
}

TEST(PilotFile, IdentifierResultJsonErrors) {
  ExpectError(Replace(kResult, "\"zeta_nm\": 0.3", "\"zeta_nm\": 0.3, \"K_x\": 1"),
              {"'parameters.K_x'", "unknown key"});
  ExpectError(Replace(kResult, ", \"zeta_nm\": 0.3", ""), {"'parameters.zeta_nm'", "missing"});
  ExpectError(Replace(kResult, "\"tau_v\": 0.3", "\"tau_v\": \"x\""), {"'parameters.tau_v'", "number"});
}

TEST(PilotFile, ShippedPilotsLoad) {
  for (const char* f : {"/pilots/no-motion.yaml", "/pilots/motion.yaml"}) {
    const PilotParams p = config::LoadPilotFile(std::string(CYBERCUE_CONFIG_DIR) + f);
    EXPECT_GT(p.K_v, 0.0) << f;
    EXPECT_GT(p.remnant.K_n, 0.0) << f;
  }
}

}  // namespace
}  // namespace cybercue::pilot
