#include "cybercue/config/chain_file.h"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cybercue::config {

using namespace washout;  // the washout types this loader fills
namespace {

constexpr const char* kShaped[] = {"fx", "fy", "fz", "p", "q", "r"};
bool IsAccel(Input in) { return in == Input::kAx || in == Input::kAy || in == Input::kAz; }

std::string JoinInputs() {
  std::string s;
  for (int i = 0; i < kInputCount; ++i) s += (s.empty() ? "" : ", ") + std::string(InputName(static_cast<Input>(i)));
  return s;
}

BlockSpec ReadBlock(io::YamlMap& b) {
  using T = BlockSpec::Type;
  BlockSpec s;
  const std::string type = b.String("type");
  const io::Range pos = io::Range::Positive();
  if (type == "gain") {
    s.type = T::kGain;
    s.k = b.Number("k");
  } else if (type == "high_pass") {
    s.type = T::kHighPass;
    s.order = static_cast<int>(b.Integer("order", 1, io::Range::Closed(1, 3)));
    s.omega = b.Number("omega", {}, pos);
    if (s.order >= 2) s.zeta = b.Number("zeta", 1.0, pos);
    if (s.order == 3) s.omega_b = b.Number("omega_b", {}, pos);
    s.k = b.Number("k", 1.0);
  } else if (type == "low_pass") {
    s.type = T::kLowPass;
    s.order = static_cast<int>(b.Integer("order", 2, io::Range::Closed(1, 2)));
    s.omega = b.Number("omega", {}, pos);
    if (s.order == 2) s.zeta = b.Number("zeta", 1.0, pos);
    s.k = b.Number("k", 1.0);
  } else if (type == "integrator") {
    s.type = T::kIntegrator;
  } else if (type == "rate_limit") {
    s.type = T::kRateLimit;
    s.rate = b.Number("rate", {}, pos);
  } else if (type == "magnitude_limit") {
    s.type = T::kMagnitudeLimit;
    s.limit = b.Number("limit", {}, pos);
  } else {
    b.Fail("type",
           "unknown block type '" + type + "' (gain, high_pass, low_pass, integrator, rate_limit, magnitude_limit)");
  }
  b.Finish();  // e.g. omega_b on an order-2 filter is an error, not ignored
  return s;
}

struct ChainType {
  std::string name;
  ChainTypeLoader load;
};
std::vector<ChainType>& ChainTypes() {
  static std::vector<ChainType> types;
  return types;
}

}  // namespace

void RegisterChainType(const std::string& type, ChainTypeLoader loader) {
  for (auto& t : ChainTypes())
    if (t.name == type) {
      t.load = loader;
      return;
    }
  ChainTypes().push_back({type, loader});
}

void ReadPilotReferencePoint(io::YamlMap& map, ChainSpec* spec) {
  if (!map.Has("pilot_reference_point")) return;
  auto rp = map.Map("pilot_reference_point");
  if (rp.Has("aircraft")) {
    const auto v = rp.Numbers("aircraft", 3);
    spec->aircraft_point = {v[0], v[1], v[2]};
  }
  if (rp.Has("cabin")) {
    const auto v = rp.Numbers("cabin", 3);
    spec->cabin_point = {v[0], v[1], v[2]};
  }
  rp.Finish();
}

ChainSpec ChainSpecFromYaml(io::YamlMap& map) {
  if (map.Has("type")) {
    const std::string type = map.String("type");
    if (type != "channels") {
      std::string known = "channels";
      for (const auto& t : ChainTypes()) {
        if (t.name == type) return t.load(map);
        known += ", " + t.name;
      }
      map.Fail("type", "unknown chain type '" + type + "' (" + known + ")");
    }
  }
  ChainSpec spec;
  spec.source = map.file();
  ReadPilotReferencePoint(map, &spec);
  if (map.Has("scale")) {
    auto sc = map.Map("scale");
    for (int i = 0; i < 6; ++i) spec.shaping.scale[static_cast<size_t>(i)] = sc.Number(kShaped[i], 1.0);
    sc.Finish();
  }
  if (map.Has("limit")) {
    auto li = map.Map("limit");
    for (int i = 0; i < 6; ++i)
      spec.shaping.limit[static_cast<size_t>(i)] = li.Number(
          kShaped[i], InputShaping::kNoLimit, {0.0, std::numeric_limits<double>::infinity(), true, false, true});
    li.Finish();
  }
  auto channels = map.MapList("channels");
  if (channels.empty()) map.Fail("channels", "at least one channel is required");
  for (auto& c : channels) {
    ChannelSpec ch;
    ch.name = c.String("name");
    const std::string in = c.String("input");
    if (!ParseInput(in, &ch.input)) c.Fail("input", "unknown input '" + in + "' (" + JoinInputs() + ")");
    const std::string out = c.String("output");
    bool found = false;
    for (int i = 0; i < 6; ++i)
      if (out == OutputName(static_cast<PoseIndex>(i))) {
        ch.output = static_cast<PoseIndex>(i);
        found = true;
      }
    if (!found) c.Fail("output", "unknown output '" + out + "' (x, y, z, roll, pitch, yaw)");
    if (IsRotational(ch.output) && IsAccel(ch.input))
      c.Fail("input", "a rotational output (" + out + ") cannot read '" + in +
                          "': the specific force is rotated with this tick's attitude, "
                          "which the rotational channels produce");
    auto blocks = c.MapList("blocks");
    if (blocks.empty()) c.Fail("blocks", "a channel needs at least one block");
    for (auto& b : blocks) {
      BlockSpec s = ReadBlock(b);
      try {
        (void)s.Build(0.01);
      } catch (const std::invalid_argument& e) {
        b.Fail("type", e.what());
      }
      ch.blocks.push_back(s);
    }
    c.Finish();
    spec.channels.push_back(std::move(ch));
  }
  map.Finish();
  return spec;
}

ChainSpec LoadChainSpec(const std::string& file) {
  auto map = io::YamlMap::LoadFile(file);
  return ChainSpecFromYaml(map);
}

}  // namespace cybercue::config
