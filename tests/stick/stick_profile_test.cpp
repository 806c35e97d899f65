// Stick profile: the raw -> u mapping against hand-computed values, its
// properties over the whole raw range, the strict loader's one-line errors,
// and the writer's round trip.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/stick/stick_profile.h"

namespace cybercue::stick {
namespace {

using cybercue::testing::ReadFile;
using cybercue::testing::TempDir;
using cybercue::testing::WriteFile;

constexpr double kTol = 1e-12;  // deg; the mapping is a few flops on exact integers

StickProfile Profile(double gain, bool invert, double deadband, int centre, int min, int max) {
  StickProfile p;
  p.gain_deg = gain;
  p.invert = invert;
  p.deadband = deadband;
  p.centre = centre;
  p.min = min;
  p.max = max;
  return p;
}

struct MapCase {
  const char* name;
  StickProfile p;
  int raw;
  double u_deg;  // computed by hand from the header's equation
};

// An asymmetric calibration used below: centre 1000, 20000 raw units up to
// max, 10000 down to min, so d = +-0.5 at raw 11000 / -4000.
const StickProfile kAsym = Profile(8.0, false, 0.0, 1000, -9000, 21000);
const StickProfile kAsymDb = Profile(8.0, false, 0.2, 1000, -9000, 21000);
const StickProfile kAsymInv = Profile(8.0, true, 0.0, 1000, -9000, 21000);
const StickProfile kAsymDbInv = Profile(8.0, true, 0.2, 1000, -9000, 21000);
const StickProfile kFull = Profile(10.0, false, 0.0, 0, kRawMin, kRawMax);

void PrintTo(const MapCase& c, std::ostream* os) { *os << c.name; }

class MapAxisTest : public ::testing::TestWithParam<MapCase> {};

TEST_P(MapAxisTest, MatchesHandComputedValue) {
  const MapCase& c = GetParam();
  EXPECT_NEAR(MapAxis(c.p, c.raw), c.u_deg, kTol) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Cases, MapAxisTest,
                         ::testing::Values(
                             // gain: full range, ends and centre
                             MapCase{"full_max", kFull, 32767, 10.0}, MapCase{"full_min", kFull, -32768, -10.0},
                             MapCase{"full_centre", kFull, 0, 0.0},
                             // asymmetric calibration: d = (raw - c)/(max - c) above, (raw - c)/(c - min) below
                             MapCase{"asym_half_up", kAsym, 11000, 4.0},        // 10000/20000 = 0.5 -> 4
                             MapCase{"asym_half_down", kAsym, -4000, -4.0},     // -5000/10000 = -0.5 -> -4
                             MapCase{"asym_quarter_down", kAsym, -1500, -2.0},  // -2500/10000
                             MapCase{"asym_max", kAsym, 21000, 8.0}, MapCase{"asym_min", kAsym, -9000, -8.0},
                             MapCase{"asym_clamp_up", kAsym, 32767, 8.0},
                             MapCase{"asym_clamp_down", kAsym, -32768, -8.0}, MapCase{"asym_centre", kAsym, 1000, 0.0},
                             // deadband 0.2, rescaled: d' = (0.5 - 0.2)/0.8 = 0.375 -> 3
                             MapCase{"db_half_up", kAsymDb, 11000, 3.0}, MapCase{"db_half_down", kAsymDb, -4000, -3.0},
                             MapCase{"db_inside", kAsymDb, 3000, 0.0},        // d = 0.1
                             MapCase{"db_edge", kAsymDb, 5000, 0.0},          // d = 0.2 exactly: still inside
                             MapCase{"db_edge_down", kAsymDb, -1000, 0.0},    // d = -0.2
                             MapCase{"db_full", kAsymDb, 21000, 8.0},         // full deflection still reaches gain
                             MapCase{"db_quarter_out", kAsymDb, 13000, 4.0},  // d = 0.6 -> 0.4/0.8 = 0.5 -> 4
                             // inversion flips the sign
                             MapCase{"inv_half_up", kAsymInv, 11000, -4.0},
                             MapCase{"inv_half_down", kAsymInv, -4000, 4.0}, MapCase{"inv_db", kAsymDbInv, -4000, 3.0},
                             MapCase{"inv_max", kAsymDbInv, 21000, -8.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// Properties over every raw value SDL can report.
TEST(MapAxis, MonotoneBoundedAndContinuousOverTheWholeRawRange) {
  for (const StickProfile& p : {kAsym, kAsymDb, kAsymInv, kFull}) {
    const double sign = p.invert ? -1.0 : 1.0;
    double prev = sign * MapAxis(p, kRawMin);
    double max_step = 0.0;
    for (int raw = kRawMin; raw <= kRawMax; ++raw) {
      const double u = sign * MapAxis(p, raw);
      ASSERT_GE(u, prev - kTol) << raw;  // non-decreasing (in the un-inverted sense)
      ASSERT_LE(std::fabs(u), p.gain_deg + kTol) << raw;
      max_step = std::max(max_step, u - prev);
      prev = u;
    }
    // No jump anywhere, including the deadband edge: one raw unit moves u by at
    // most gain/(1 - db) per (smaller half-span).
    const double smaller_span = std::min(p.max - p.centre, p.centre - p.min);
    EXPECT_LE(max_step, p.gain_deg / (1.0 - p.deadband) / smaller_span + kTol);
  }
}

// --- loader -------------------------------------------------------------

TEST(LoadStickProfile, ReadsEveryKey) {
  TempDir dir;
  const std::string f = dir / "stick.yaml";
  WriteFile(f,
            "device: \"Thrustmaster\"\naxis: 2\ninvert: true\ngain: 12.5\ndeadband: 0.05\n"
            "centre: -120\nmin: -31000\nmax: 30500\n");
  const StickProfile p = LoadStickProfile(f);
  EXPECT_EQ(p.device, "Thrustmaster");
  EXPECT_EQ(p.axis, 2);
  EXPECT_TRUE(p.invert);
  EXPECT_EQ(p.gain_deg, 12.5);
  EXPECT_EQ(p.deadband, 0.05);
  EXPECT_EQ(p.centre, -120);
  EXPECT_EQ(p.min, -31000);
  EXPECT_EQ(p.max, 30500);
  EXPECT_EQ(p.file, f);
}

TEST(LoadStickProfile, DefaultsAreTheDocumentedOnes) {
  TempDir dir;
  const std::string f = dir / "stick.yaml";
  WriteFile(f, "gain: 10\n");
  const StickProfile p = LoadStickProfile(f);
  EXPECT_EQ(p.device, "");
  EXPECT_EQ(p.axis, 0);
  EXPECT_FALSE(p.invert);
  EXPECT_EQ(p.deadband, 0.0);
  EXPECT_EQ(p.centre, 0);
  EXPECT_EQ(p.min, -32768);
  EXPECT_EQ(p.max, 32767);
}

TEST(LoadStickProfile, ExampleConfigLoads) {
  const StickProfile p = LoadStickProfile(std::string(CYBERCUE_CONFIG_DIR) + "/sticks/example.yaml");
  EXPECT_GT(p.gain_deg, 0.0);
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* key;   // the key the message must name
  int line;          // the line it must name (0: no line, e.g. a missing key)
  const char* what;  // a fragment of the problem
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadProfileTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadProfileTest, OneLineErrorNamingFileLineAndKey) {
  const BadCase& c = GetParam();
  TempDir dir;
  const std::string f = dir / "bad.yaml";
  WriteFile(f, c.yaml);
  try {
    LoadStickProfile(f);
    FAIL() << c.name << ": no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind(f, 0), 0u) << m;  // starts with the file
    if (c.line > 0) EXPECT_NE(m.find(f + ":" + std::to_string(c.line) + ":"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("key '") + c.key + "'"), std::string::npos) << m;
    EXPECT_NE(m.find(c.what), std::string::npos) << m;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadProfileTest,
    ::testing::Values(BadCase{"unknown_key", "gain: 10\ngian_deg: 5\n", "gian_deg", 2, "unknown key"},
                      BadCase{"gain_zero", "axis: 0\ngain: 0\n", "gain", 2, "outside"},
                      BadCase{"gain_negative", "gain: -3\n", "gain", 1, "outside"},
                      BadCase{"gain_inf", "gain: .inf\n", "gain", 1, "finite"},
                      BadCase{"gain_missing", "axis: 1\n", "gain", 0, "missing"},
                      BadCase{"gain_text", "gain: lots\n", "gain", 1, "expected a number"},
                      BadCase{"min_eq_centre", "gain: 10\ncentre: 100\nmin: 100\n", "min", 3, "below centre"},
                      BadCase{"min_above_centre", "gain: 10\nmin: 5000\ncentre: 100\n", "min", 2, "below centre"},
                      BadCase{"max_le_centre", "gain: 10\ncentre: 100\nmax: -5\n", "max", 3, "above centre"},
                      BadCase{"deadband_one", "gain: 10\ndeadband: 1\n", "deadband", 2, "outside"},
                      BadCase{"deadband_negative", "gain: 10\ndeadband: -0.1\n", "deadband", 2, "outside"},
                      BadCase{"axis_negative", "gain: 10\naxis: -1\n", "axis", 2, "outside"},
                      BadCase{"axis_fraction", "gain: 10\naxis: 1.5\n", "axis", 2, "integer"},
                      BadCase{"invert_not_bool", "gain: 10\ninvert: maybe\n", "invert", 2, "true or false"},
                      BadCase{"centre_out_of_range", "gain: 10\ncentre: 40000\n", "centre", 2, "outside"},
                      BadCase{"device_not_string", "gain: 10\ndevice: [a, b]\n", "device", 2, "string"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(LoadStickProfile, MissingFileNamesIt) {
  const std::string f = "/nonexistent/dir/stick.yaml";
  try {
    LoadStickProfile(f);
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(f, 0), 0u) << m;
    EXPECT_NE(m.find("cannot open"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

// --- writer -------------------------------------------------------------

TEST(WriteStickProfile, RoundTripsEveryField) {
  TempDir dir;
  StickProfile p = Profile(7.25, true, 0.125, -321, -30001, 29999);
  p.axis = 3;
  p.device = "Thrust: \"T.16000M\" #1";  // quotes, colon and hash survive
  const std::string f = dir / "out.yaml";
  WriteStickProfile(f, p);
  const StickProfile q = LoadStickProfile(f);
  EXPECT_EQ(q.device, p.device);
  EXPECT_EQ(q.axis, p.axis);
  EXPECT_EQ(q.invert, p.invert);
  EXPECT_EQ(q.gain_deg, p.gain_deg);
  EXPECT_EQ(q.deadband, p.deadband);
  EXPECT_EQ(q.centre, p.centre);
  EXPECT_EQ(q.min, p.min);
  EXPECT_EQ(q.max, p.max);
  // A gain with no short decimal form comes back bit for bit.
  p.gain_deg = 0.1 + 0.2;
  WriteStickProfile(f, p);
  EXPECT_EQ(LoadStickProfile(f).gain_deg, 0.1 + 0.2);
}

TEST(WriteStickProfile, InvalidProfileWritesNothing) {
  TempDir dir;
  const std::string f = dir / "never.yaml";
  StickProfile p = Profile(5.0, false, 0.0, 0, 10, 20000);  // min above centre
  EXPECT_THROW(WriteStickProfile(f, p), InputError);
  EXPECT_FALSE(std::filesystem::exists(f));
  p = Profile(0.0, false, 0.0, 0, -100, 100);  // gain 0
  EXPECT_THROW(WriteStickProfile(f, p), InputError);
  EXPECT_FALSE(std::filesystem::exists(f));
}

// The draft docs list every key of the one table.
TEST(StickDocs, NameEveryProfileKey) {
  const std::string doc = ReadFile(std::string(CYBERCUE_CONFIG_DIR) + "/../docs/stick.md");
  ASSERT_FALSE(doc.empty());
  for (const ProfileKey& k : kProfileKeys)
    EXPECT_NE(doc.find(std::string("`") + k.key + "`"), std::string::npos) << k.key;
}

}  // namespace
}  // namespace cybercue::stick
