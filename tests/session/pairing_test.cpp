// cybercue experiment with data: DIR reads a session's folders: a .csv and a
// .lcm of the same stem are one run (read from the CSV); an unpaired mix is
// refused; training/ and aborted/ subfolders are not runs.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/config/task_config.h"

namespace cybercue {
namespace {

using testing::TempDir;
using testing::WriteFile;

experiment::Plan Load(const TempDir& t) {
  WriteFile(t / "plan.yaml", "conditions: [no-motion]\ndata: runs\n");
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  return experiment::LoadPlan(t / "plan.yaml", cfg);
}

TEST(Pairing, PairedCsvAndLcmCountOnceFromTheCsv) {
  TempDir t;
  const std::string d = t / "runs/S1/no-motion";
  std::filesystem::create_directories(d + "/training");
  std::filesystem::create_directories(d + "/aborted");
  for (const char* f : {"rep1.csv", "rep1.lcm", "rep2.csv", "rep2.lcm", "training/run1.csv", "training/run1.lcm",
                        "aborted/rep3-a1.lcm", "rep3.lcm.part"})
    WriteFile(d + "/" + f, "x");
  const auto plan = Load(t);
  ASSERT_EQ(plan.units.size(), 1u);
  ASSERT_EQ(plan.units[0].files.size(), 2u);
  EXPECT_EQ(std::filesystem::path(plan.units[0].files[0]).filename(), "rep1.csv");
  EXPECT_EQ(std::filesystem::path(plan.units[0].files[1]).filename(), "rep2.csv");
}

class Unpaired : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(Unpaired, IsRefusedNamingTheOddFile) {
  TempDir t;
  const std::string d = t / "runs/S1/no-motion";
  std::filesystem::create_directories(d);
  for (const char* f : {"rep1.csv", "rep1.lcm", GetParam().first}) WriteFile(d + "/" + f, "x");
  try {
    Load(t);
    FAIL() << "accepted an unpaired mix";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("holds both run CSVs and .lcm host logs"), std::string::npos) << w;
    EXPECT_NE(w.find(GetParam().second), std::string::npos) << w;
    EXPECT_NE(w.find("plan.yaml: key 'data'"), std::string::npos) << w;
    EXPECT_EQ(w.find('\n'), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Files, Unpaired,
                         ::testing::Values(std::pair{"rep2.csv", "rep2.csv has no rep2.lcm"},
                                           std::pair{"rep2.lcm", "rep2.lcm has no rep2.csv"}));

TEST(Pairing, OneKindAloneStillWorks) {
  for (const char* ext : {".csv", ".lcm"}) {
    TempDir t;
    const std::string d = t / "runs/S1/no-motion";
    std::filesystem::create_directories(d);
    WriteFile(d + "/r1" + ext, "x");
    WriteFile(d + "/r2" + ext, "x");
    EXPECT_EQ(Load(t).units[0].files.size(), 2u) << ext;
  }
}

}  // namespace
}  // namespace cybercue
