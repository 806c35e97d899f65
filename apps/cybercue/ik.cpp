// cybercue ik / cybercue fk: Stewart platform kinematics from the command line.
//   cybercue ik --platform FILE --pose x,y,z,roll,pitch,yaw     (m, deg) -> l1..l6 (m)
//   cybercue ik --platform FILE --poses in.csv --out out.csv    batch: x,y,z,roll,pitch,yaw -> l1..l6
//   cybercue fk --platform FILE --lengths l1,...,l6             (m) -> x,y,z (m), roll,pitch,yaw (deg)
// Output is CSV text: a header line, then values. Bad input: one-line error,
// exit 1, no output file.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/number.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/units.h"

namespace cybercue::app {
namespace {

std::vector<double> ParseList(const std::string& text, const char* option, size_t n) {
  std::vector<double> v;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t comma = text.find(',', pos);
    const std::string cell = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const double x = std::strtod(cell.c_str(), &end);
    if (cell.empty() || *end != '\0' || !std::isfinite(x))
      throw InputError(std::string(option) + ": '" + cell + "' is not a finite number (expected " + std::to_string(n) +
                       " comma-separated numbers)");
    v.push_back(x);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (v.size() != n)
    throw InputError(std::string(option) + ": expected " + std::to_string(n) + " comma-separated numbers, got " +
                     std::to_string(v.size()));
  return v;
}

platform::Pose PoseFromEdge(const double* v) {
  platform::Pose q;
  q << v[0], v[1], v[2], v[3] * kDegToRad, v[4] * kDegToRad, v[5] * kDegToRad;
  return q;
}

void WarnIfOutOfRange(const platform::StewartPlatform& sp, const platform::Legs& l, const std::string& where) {
  const auto& g = sp.geometry();
  for (int i = 0; i < 6; ++i)
    if (!(l[i] >= g.leg_min && l[i] <= g.leg_max))
      std::fprintf(stderr, "cybercue: warning: %sl%d = %s m is outside leg_length [%s, %s] m\n", where.c_str(), i + 1,
                   io::FormatNumber(l[i]).c_str(), io::FormatNumber(g.leg_min).c_str(),
                   io::FormatNumber(g.leg_max).c_str());
}

struct IkOptions {
  std::string platform, pose, poses, out;
};

int RunIk(const IkOptions& o) {
  const auto cfg = config::LoadPlatformConfig(o.platform.empty() ? config::DefaultPlatformFile() : o.platform);
  const platform::StewartPlatform sp(cfg.geometry);
  if (!o.pose.empty()) {
    if (!o.out.empty()) throw InputError("--out goes with --poses, not --pose");
    const auto v = ParseList(o.pose, "--pose", 6);
    const auto l = sp.InverseKinematics(PoseFromEdge(v.data()));
    WarnIfOutOfRange(sp, l, "");
    std::printf("l1,l2,l3,l4,l5,l6\n");
    for (int i = 0; i < 6; ++i) std::printf("%s%s", io::FormatNumber(l[i]).c_str(), i < 5 ? "," : "\n");
    return 0;
  }
  if (o.out.empty()) throw InputError("--poses needs --out FILE");
  const auto t = io::ReadCsv(o.poses);
  const char* names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  std::vector<const std::vector<double>*> cols;
  for (const char* n : names) cols.push_back(&t.Column(n));
  io::AtomicFile f(o.out);
  std::fprintf(f.get(), "l1,l2,l3,l4,l5,l6\n");
  int outside = 0;
  for (size_t r = 0; r < t.rows(); ++r) {
    double v[6];
    for (int c = 0; c < 6; ++c) v[c] = (*cols[static_cast<size_t>(c)])[r];
    const auto l = sp.InverseKinematics(PoseFromEdge(v));
    if (!sp.InRange(l)) ++outside;
    for (int i = 0; i < 6; ++i) std::fprintf(f.get(), "%s%s", io::FormatNumber(l[i]).c_str(), i < 5 ? "," : "\n");
  }
  f.Commit();
  if (outside)
    std::fprintf(stderr, "cybercue: warning: %d of %zu poses need legs outside leg_length\n", outside, t.rows());
  return 0;
}

struct FkOptions {
  std::string platform, lengths;
};

int RunFk(const FkOptions& o) {
  const std::string file = o.platform.empty() ? config::DefaultPlatformFile() : o.platform;
  const auto cfg = config::LoadPlatformConfig(file);
  const platform::StewartPlatform sp(cfg.geometry);
  const auto v = ParseList(o.lengths, "--lengths", 6);
  platform::Legs l;
  for (int i = 0; i < 6; ++i) l[i] = v[static_cast<size_t>(i)];
  const auto& g = cfg.geometry;
  for (int i = 0; i < 6; ++i)
    if (!(l[i] >= g.leg_min && l[i] <= g.leg_max))
      throw InputError("--lengths: l" + std::to_string(i + 1) + " = " + io::FormatNumber(l[i]) +
                       " m is outside leg_length [" + io::FormatNumber(g.leg_min) + ", " + io::FormatNumber(g.leg_max) +
                       "] m of " + file);
  const auto r = sp.ForwardKinematics(l, platform::Pose::Zero());
  if (!r.ok())
    throw InputError("forward kinematics from neutral failed: " + std::string(platform::FkStatusName(r.status)) +
                     " (residual " + io::FormatNumber(r.residual) + " m after " + std::to_string(r.iterations) +
                     " iterations); these lengths have no nearby pose");
  std::printf("x,y,z,roll,pitch,yaw\n%s,%s,%s,%s,%s,%s\n", io::FormatNumber(r.pose[0]).c_str(),
              io::FormatNumber(r.pose[1]).c_str(), io::FormatNumber(r.pose[2]).c_str(),
              io::FormatNumber(r.pose[3] / kDegToRad).c_str(), io::FormatNumber(r.pose[4] / kDegToRad).c_str(),
              io::FormatNumber(r.pose[5] / kDegToRad).c_str());
  return 0;
}

Registrar ik_reg{
    "ik", "Inverse kinematics: platform pose (m, deg) to the six leg lengths (m)", [](CLI::App& sub) -> Action {
      auto o = std::make_shared<IkOptions>();
      sub.add_option("--platform", o->platform,
                     "Platform geometry YAML (default: shipped config/platform/simona.yaml)");
      auto* pose = sub.add_option("--pose", o->pose,
                                  "x,y,z,roll,pitch,yaw: displacement from neutral in m, Euler angles in deg "
                                  "(use --pose=-0.1,... for a leading minus)");
      auto* poses = sub.add_option("--poses", o->poses, "Batch input CSV with columns x,y,z,roll,pitch,yaw (m, deg)");
      sub.add_option("--out", o->out, "Batch output CSV with columns l1..l6 (m), written atomically");
      pose->excludes(poses);
      return [o, pose, poses] {
        if (pose->count() == 0 && poses->count() == 0) throw InputError("give --pose or --poses");
        return RunIk(*o);
      };
    }};

Registrar fk_reg{"fk", "Forward kinematics: six leg lengths (m) to the platform pose (m, deg)",
                 [](CLI::App& sub) -> Action {
                   auto o = std::make_shared<FkOptions>();
                   sub.add_option("--platform", o->platform,
                                  "Platform geometry YAML (default: shipped config/platform/simona.yaml)");
                   sub.add_option("--lengths", o->lengths, "l1,...,l6 in m")->required();
                   return [o] { return RunFk(*o); };
                 }};

}  // namespace
}  // namespace cybercue::app
