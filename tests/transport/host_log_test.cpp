// A host LCM log read back as a run equals the host's own run CSV.
#include "cybercue/transport/host_log.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/cli.h"

namespace cybercue::transport {
namespace {

TEST(HostLog, ReadsBackTheRunTheHostWroteAsCsv) {
  cybercue::testing::TempDir d;
  const std::string ref = std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv";
  const auto r = cybercue::testing::RunCybercue("host --condition k1-w0.5 --stick " + ref +
                                                " --duration 1 --no-platform --lcm-url memq:// --log " + d / "run.lcm" +
                                                " --csv " + d / "run.csv" + " --rt-priority 0 --no-mlock");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto log = ReadHostLog(d / "run.lcm");
  const auto csv = io::ReadRunCsv(d / "run.csv");
  ASSERT_EQ(log.size(), 100u);
  ASSERT_EQ(csv.size(), 100u);
  constexpr double kTol = 1e-15;  // both are the same doubles, degrees -> rad once each
  for (size_t k = 0; k < log.size(); ++k) {
    EXPECT_EQ(log.t[k], csv.t[k]);
    EXPECT_NEAR(log.phi[k], csv.phi[k], kTol);
    EXPECT_NEAR(log.e[k], csv.e[k], kTol);
    EXPECT_NEAR(log.phi_w[k], csv.phi_w[k], kTol);
    EXPECT_NEAR(log.u[k], csv.u[k], kTol);
    EXPECT_NEAR(log.ft[k], csv.ft[k], kTol);
  }
}

TEST(HostLog, RejectsGarbage) {
  cybercue::testing::TempDir d;
  cybercue::testing::WriteFile(d / "bad.lcm", "not an lcm log");
  try {
    ReadHostLog(d / "bad.lcm");
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.lcm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cybercue::transport
