// The optional simulator-cue run-CSV columns: appended after the standard
// columns, which stay byte-identical, and equal to the closed form of a
// static tilt and a roll-rate ramp.
#include "cybercue/cueing/run_columns.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/io/csv.h"

namespace cybercue::cueing {
namespace {

constexpr double kDt = 0.01;
constexpr double kTol = 1e-9;  // file round trip keeps 17 significant digits

std::vector<task::RunRow> Rows() {
  std::vector<task::RunRow> rows(50);
  for (size_t k = 0; k < rows.size(); ++k) {
    rows[k].k = static_cast<int64_t>(k);
    rows[k].t = static_cast<double>(k) * kDt;
    rows[k].pose[4] = 0.1;                             // static pitch, rad
    rows[k].pose[3] = 0.002 * static_cast<double>(k);  // roll at 0.2 rad/s
  }
  return rows;
}

TEST(RunColumnsTest, AppendedAfterUnchangedStandardColumns) {
  cybercue::testing::TempDir d;
  const auto rows = Rows();
  io::WriteRunCsv(d / "plain.csv", rows);
  const auto extra = SimulatorCueColumns(rows, Eigen::Vector3d::Zero(), kDt);
  io::WriteRunCsv(d / "cue.csv", rows, &extra);
  std::istringstream plain(cybercue::testing::ReadFile(d / "plain.csv")),
      cue(cybercue::testing::ReadFile(d / "cue.csv"));
  std::string a, b;
  int lines = 0;
  while (std::getline(plain, a) && std::getline(cue, b)) {
    ASSERT_EQ(b.substr(0, a.size()), a) << "line " << lines;
    if (lines == 0) EXPECT_EQ(b.substr(a.size()), ",f_x_sim,f_y_sim,f_z_sim,p_sim,q_sim,r_sim");
    ++lines;
  }
  EXPECT_EQ(lines, 51);
  const auto table = io::ReadCsv(d / "cue.csv");
  const double th = 0.1, rate = 0.2;
  for (size_t k = 1; k + 1 < rows.size(); ++k) {
    const double phi = 0.002 * static_cast<double>(k);
    // Static pitch, rolling: f = R^T (0, 0, -g) + g e_z; p = phi_dot (deg/s).
    EXPECT_NEAR(table.Column("f_x_sim")[k], washout::kGravity * std::sin(th), kTol);
    EXPECT_NEAR(table.Column("f_y_sim")[k], -washout::kGravity * std::cos(th) * std::sin(phi), kTol);
    EXPECT_NEAR(table.Column("p_sim")[k], rate * 180 / std::numbers::pi, 1e-6);
    EXPECT_NEAR(table.Column("q_sim")[k], 0.0, 1e-6);
  }
}

}  // namespace
}  // namespace cybercue::cueing
