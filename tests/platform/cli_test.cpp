// cybercue ik / fk as a user runs them: values equal the library's, batch
// files are complete or absent, bad input is one line and a non-zero exit.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/io/csv.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/platform/stewart.h"

namespace cybercue::platform {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRoundTripTol = 1e-8;  // m / deg, FK tolerance 1e-9 m on the legs

struct CliRun {
  int rc;
  std::string out, err;
};

CliRun Cli(const std::string& args) {
  const testing::TempDir dir;  // removed with the file on return
  const std::string err_file = dir / "cli.err";
  const std::string cmd = std::string(CYBERCUE_BIN) + " " + args + " 2>" + err_file;
  CliRun r{};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.rc = WEXITSTATUS(status);
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

std::vector<double> ValuesLine(const std::string& out) {
  std::istringstream in(out);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  std::vector<double> v;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
  return v;
}

TEST(CliTest, IkPrintsLibraryLegs) {
  const CliRun r = Cli("ik --pose=-0.1,0.05,0.1,5,-3,2");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')), "l1,l2,l3,l4,l5,l6");
  const auto v = ValuesLine(r.out);
  ASSERT_EQ(v.size(), 6u);
  StewartPlatform sp(config::LoadPlatformConfig(config::DefaultPlatformFile()).geometry);
  Pose q;
  q << -0.1, 0.05, 0.1, 5 * kDeg, -3 * kDeg, 2 * kDeg;
  const Legs l = sp.InverseKinematics(q);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(v[static_cast<size_t>(i)], l[i]);  // round-trip decimal
}

TEST(CliTest, FkInvertsIk) {
  const CliRun ik = Cli("ik --pose=0.05,-0.1,-0.08,-4,6,10");
  ASSERT_EQ(ik.rc, 0);
  const std::string lengths = ik.out.substr(ik.out.find('\n') + 1, ik.out.rfind('\n') - ik.out.find('\n') - 1);
  const CliRun fk = Cli("fk --lengths " + lengths);
  ASSERT_EQ(fk.rc, 0) << fk.err;
  EXPECT_EQ(fk.out.substr(0, fk.out.find('\n')), "x,y,z,roll,pitch,yaw");
  const auto v = ValuesLine(fk.out);
  const double want[6] = {0.05, -0.1, -0.08, -4, 6, 10};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(v[static_cast<size_t>(i)], want[i], kRoundTripTol);
}

TEST(CliTest, BatchIkWritesAllRows) {
  const testing::TempDir dir;
  const std::string in = dir / "poses.csv", out = dir / "legs.csv";
  std::ofstream(in) << "x,y,z,roll,pitch,yaw\n0,0,0,0,0,0\n0.1,0,0,0,0,10\n0,0.05,-0.1,3,2,1\n";
  std::filesystem::remove(out);
  const CliRun r = Cli("ik --poses " + in + " --out " + out);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto t = io::ReadCsv(out);
  EXPECT_EQ(t.header, (std::vector<std::string>{"l1", "l2", "l3", "l4", "l5", "l6"}));
  ASSERT_EQ(t.rows(), 3u);
  StewartPlatform sp(config::LoadPlatformConfig(config::DefaultPlatformFile()).geometry);
  Pose q;
  q << 0, 0.05, -0.1, 3 * kDeg, 2 * kDeg, 1 * kDeg;
  const Legs l = sp.InverseKinematics(q);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(t.columns[static_cast<size_t>(i)][2], l[i]);
}

TEST(CliTest, BadInputIsOneLineNonZeroAndNoFile) {
  const testing::TempDir dir;
  const std::string in = dir / "bad-poses.csv", out = dir / "bad-legs.csv";
  std::ofstream(in) << "x,y,z,roll,pitch\n0,0,0,0,0\n";
  std::filesystem::remove(out);
  for (const std::string& args :
       {"ik --poses " + in + " --out " + out, std::string("ik --pose 1,2,3"), std::string("ik --pose 0,0,0,0,0,nan"),
        std::string("fk --lengths 2.8,2.8,2.8,2.8,2.8,9"),
        std::string("ik --platform /no/such.yaml --pose 0,0,0,0,0,0"), std::string("fk --lengths 2.8,2.8")}) {
    const CliRun r = Cli(args);
    EXPECT_NE(r.rc, 0) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_NE(r.err.find("cybercue: error: "), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliTest, HelpWorks) {
  for (const char* c : {"ik --help", "fk --help"}) {
    const CliRun r = Cli(c);
    EXPECT_EQ(r.rc, 0);
    EXPECT_NE(r.out.find("--platform"), std::string::npos);
  }
}

}  // namespace
}  // namespace cybercue::platform
