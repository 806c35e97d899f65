// cybercue simulate end to end: row count, format shared with replay,
// determinism per seed, --remnant off, --pilot with an identifier result, bad
// input leaving no file. Runs the built executable (CYBERCUE_BIN).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string err;
};

fs::path TempDir() {
  const fs::path d = fs::temp_directory_path() / ("cybercue_pilot_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunCli(const std::string& args) {
  const fs::path err = TempDir() / "stderr.txt";
  const std::string cmd = std::string(CYBERCUE_BIN) + " " + args + " 2>" + err.string() + " >/dev/null";
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, Slurp(err)};
}

std::string Simulate(const std::string& name, const std::string& extra) {
  const fs::path out = TempDir() / name;
  const Result r = RunCli("simulate --condition k1-w0.5 " + extra + " --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.err;
  return Slurp(out);
}

TEST(PilotSimulateCli, HeaderAndRowCount) {
  const std::string csv = Simulate("a.csv", "--seed 7");
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t,ft,fd,phi,e,phi_w,u", 0), 0u) << line;
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 9000);
  EXPECT_EQ(last.rfind("89.99,", 0), 0u) << last;
}

TEST(PilotSimulateCli, SameSeedSameBytesDifferentSeedDifferent) {
  const std::string a = Simulate("s1a.csv", "--seed 1");
  const std::string b = Simulate("s1b.csv", "--seed 1");
  const std::string c = Simulate("s2.csv", "--seed 2");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(PilotSimulateCli, RemnantOffIgnoresSeed) {
  const std::string a = Simulate("off1.csv", "--seed 1 --remnant off");
  const std::string b = Simulate("off2.csv", "--seed 99 --remnant off");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, Simulate("on1.csv", "--seed 1"));
}

TEST(PilotSimulateCli, DefaultPilotDependsOnCondition) {
  const fs::path d = TempDir();
  ASSERT_EQ(RunCli("simulate --condition no-motion --remnant off --out " + (d / "nm_default.csv").string()).status, 0);
  ASSERT_EQ(RunCli("simulate --condition no-motion --remnant off --pilot " + std::string(CYBERCUE_CONFIG_DIR) +
                   "/pilots/no-motion.yaml --out " + (d / "nm_explicit.csv").string())
                .status,
            0);
  EXPECT_EQ(Slurp(d / "nm_default.csv"), Slurp(d / "nm_explicit.csv"));
}

TEST(PilotSimulateCli, IdentifierResultAsPilot) {
  const fs::path d = TempDir();
  {
    std::ofstream j(d / "result.json");
    j << R"({"model": "fig4", "parameters": {"K_v": 1.8, "T_L": 0.2, "tau_v": 0.28, "K_m": 2.0,)"
         R"( "tau_m": 0.18, "omega_nm": 10.0, "zeta_nm": 0.25}, "vaf": 0.8})";
  }
  {
    std::ofstream y(d / "same.yaml");
    y << "K_v: 1.8\nT_L: 0.2\ntau_v: 0.28\nK_m: 2.0\ntau_m: 0.18\nomega_nm: 10.0\nzeta_nm: 0.25\n"
         "remnant: {K_n: 0.01, T_n: 0.2}\n";
  }
  const std::string a = Simulate("json.csv", "--pilot " + (d / "result.json").string());
  const std::string b = Simulate("yaml_off.csv", "--remnant off --pilot " + (d / "same.yaml").string());
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);  // a result file means remnant off
}

TEST(PilotSimulateCli, BadPilotOneLineErrorNoFile) {
  const fs::path d = TempDir();
  {
    std::ofstream y(d / "bad.yaml");
    y << "K_v: 1.8\nT_L: 0.2\ntau_v: .nan\nK_m: 2.0\ntau_m: 0.18\nomega_nm: 10.0\nzeta_nm: 0.25\n"
         "remnant: {K_n: 0.01, T_n: 0.2}\n";
  }
  const fs::path out = d / "never.csv";
  fs::remove(out);
  const Result r =
      RunCli("simulate --condition k1-w0.5 --pilot " + (d / "bad.yaml").string() + " --out " + out.string());
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(r.err.find("bad.yaml:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'tau_v'"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find("never.csv"), std::string::npos) << e.path();
}

TEST(PilotSimulateCli, BadConditionAndRemnantValue) {
  const fs::path out = TempDir() / "never2.csv";
  EXPECT_NE(RunCli("simulate --condition nonsense --out " + out.string()).status, 0);
  EXPECT_NE(RunCli("simulate --condition k1-w0.5 --remnant maybe --out " + out.string()).status, 0);
  EXPECT_FALSE(fs::exists(out));
}

TEST(PilotLoopCli, PrintsBothLoops) {
  const fs::path out = TempDir() / "loop.json";
  ASSERT_EQ(std::system((std::string(CYBERCUE_BIN) + " loop --condition one-to-one --json > " + out.string()).c_str()),
            0);
  const std::string j = Slurp(out);
  EXPECT_NE(j.find("\"disturbance\": {\"crossover_rad_s\": "), std::string::npos) << j;
  EXPECT_NE(j.find("\"target\": {\"crossover_rad_s\": "), std::string::npos) << j;
  EXPECT_NE(j.find("\"stable\": true"), std::string::npos) << j;
}

}  // namespace
