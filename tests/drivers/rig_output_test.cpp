// Rig templates: hand-built frames of the three shipped styles, the bytes a
// serial output writes through a pseudo-terminal pair decoded back to the
// setpoints within one count, and the one-line errors of bad templates and
// URLs.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/drivers/moog_driver.h"
#include "cybercue/drivers/platform_url.h"
#include "cybercue/drivers/rig_output.h"
#include "cybercue/drivers/rig_template.h"
#include "cybercue/error.h"

namespace cybercue::drivers {
namespace {

const std::string kConfig = CYBERCUE_CONFIG_DIR;

platform::PlatformConfig Moog() { return config::LoadPlatformConfig(kConfig + "/platform/moog-6dof2000e.yaml"); }

std::vector<uint8_t> Frame(const std::string& tmpl, const double* legs, const double* pose) {
  const auto t = LoadRigTemplate(kConfig + "/rigs/" + tmpl, Moog());
  std::vector<uint8_t> out(t.frame_bytes + 8);
  out.resize(EncodeRigFrame(t, legs, pose, out.data(), out.size()));
  return out;
}

TEST(RigTemplate, Smc3FramesByHand) {
  const double legs[6] = {};
  const double pose[6] = {0, 0, -0.1, 0.0, 0.35, 0};  // x y z roll pitch yaw
  // roll 0 of [-0.35, 0.35] -> 511.5 -> 512 = 02 00; pitch at the top -> 1023
  // = 03 FF; z at the bottom -> 0.
  const std::vector<uint8_t> expect = {0x5B, 0x41, 0x02, 0x00, 0x5D, 0x5B, 0x42, 0x03,
                                       0xFF, 0x5D, 0x5B, 0x43, 0x00, 0x00, 0x5D};
  EXPECT_EQ(Frame("smc3.yaml", legs, pose), expect);
  EXPECT_EQ(LoadRigTemplate(kConfig + "/rigs/smc3.yaml", Moog()).baud, 500000);
}

TEST(RigTemplate, FlyptFramesByHand) {
  // Mid-stroke (0.96 + 1.44) / 2 = 1.2 m -> 0x7FFFFF; leg_max -> 0xFFFFFE; leg_min -> 0.
  const double legs[6] = {1.2, 1.44, 0.96, 1.2, 1.2, 1.2};
  const double pose[6] = {};
  std::vector<uint8_t> expect = {0xFF, 0xFF, 0x7F, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0x00, 0x00, 0x00};
  for (int i = 0; i < 3; ++i) expect.insert(expect.end(), {0x7F, 0xFF, 0xFF});
  for (int i = 0; i < 2; ++i) expect.insert(expect.end(), {0x7F, 0xFF, 0xFF});  // axes 7, 8 at mid
  expect.insert(expect.end(), {0x0A, 0x0D});
  EXPECT_EQ(Frame("flypt-motion4sim.yaml", legs, pose), expect);
  EXPECT_EQ(LoadRigTemplate(kConfig + "/rigs/flypt-motion4sim.yaml", Moog()).baud, 250000);
}

TEST(RigTemplate, Esp32FramesByHand) {
  const double legs[6] = {};
  const double pose[6] = {0.05, 0, 0, 0, 0, 0};
  // x at the top -> FFFF; zeros -> 32767.5 -> 32768 = 00 80 (little-endian);
  // XOR over the 12 payload bytes = FF^FF^(80 five times) = 80.
  const std::vector<uint8_t> expect = {0xAA, 0x55, 0xFF, 0xFF, 0x00, 0x80, 0x00, 0x80,
                                       0x00, 0x80, 0x00, 0x80, 0x00, 0x80, 0x80};
  EXPECT_EQ(Frame("esp32-rotary-stewart.yaml", legs, pose), expect);
  EXPECT_EQ(LoadRigTemplate(kConfig + "/rigs/esp32-rotary-stewart.yaml", Moog()).rate_hz, 1000.0);
}

// Reads back a stream of frames with the template's layout, written here
// independently of the encoder: literals must match, checksums must hold,
// each field's code maps back to lo + (code - code_lo) / (code_hi - code_lo) * (hi - lo).
struct Decoded {
  std::vector<std::vector<double>> frames;  // the field values of each good frame
  int bad = 0;
};

Decoded DecodeStream(const RigTemplate& t, const std::vector<uint8_t>& s) {
  Decoded d;
  size_t pos = 0;
  while (pos + t.frame_bytes <= s.size()) {
    const uint8_t* f = s.data() + pos;
    bool ok = true;
    size_t k = 0;
    std::vector<double> values;
    for (const auto& it : t.items) {
      if (it.kind == RigItem::Kind::kBytes) {
        ok = ok && std::memcmp(f + k, it.literal.data(), it.literal.size()) == 0;
        k += it.literal.size();
      } else if (it.kind == RigItem::Kind::kField) {
        uint64_t code = 0;
        for (int b = 0; b < it.width; ++b) {
          const uint64_t byte = f[k + b];
          code |= t.little_endian ? byte << (8 * b) : byte << (8 * (it.width - 1 - b));
        }
        k += static_cast<size_t>(it.width);
        if (it.source == kRigConstSource) {
          ok = ok && code == it.const_code;
        } else {
          values.push_back(it.lo + (static_cast<double>(code) - static_cast<double>(it.code_lo)) /
                                       static_cast<double>(it.code_hi - it.code_lo) * (it.hi - it.lo));
        }
      } else {
        uint8_t x = 0;
        for (int b = it.from; b < it.to; ++b) x = it.xor_sum ? x ^ f[b] : static_cast<uint8_t>(x + f[b]);
        ok = ok && f[k] == x;
        k += 1;
      }
    }
    if (ok) {
      d.frames.push_back(values);
      pos += t.frame_bytes;
    } else {
      ++d.bad;
      ++pos;  // resynchronise
    }
  }
  return d;
}

class RigPty : public ::testing::TestWithParam<const char*> {};

TEST_P(RigPty, BytesOnThePtyDecodeBackWithinOneCount) {
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(openpty(&master, &slave, name, nullptr, nullptr), 0);
  const auto plat = Moog();
  const auto url = ParsePlatformUrl(std::string("serial://") + name + "?format=rigs/" + GetParam());
  RigOutput out(url, plat, 0.01);
  const RigTemplate& t = out.tmpl();
  // Setpoints inside every field's range, random but fixed.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  RigSample s;
  std::vector<double> expect;
  for (const auto& it : t.items) {
    if (it.kind != RigItem::Kind::kField || it.source == kRigConstSource) continue;
    const double v = it.lo + u(rng) * (it.hi - it.lo);
    (it.source < 6 ? s.legs[it.source] : s.pose[it.source - 6]) = v;
  }
  for (const auto& it : t.items)
    if (it.kind == RigItem::Kind::kField && it.source != kRigConstSource)
      expect.push_back(it.source < 6 ? s.legs[it.source] : s.pose[it.source - 6]);
  out.Start();
  std::vector<uint8_t> bytes;
  const int64_t t_end = MonotonicNs() + 300'000'000;
  while (MonotonicNs() < t_end) {
    s.t_ns = MonotonicNs();
    out.Push(s);
    pollfd p{master, POLLIN, 0};
    if (::poll(&p, 1, 10) > 0) {
      uint8_t buf[4096];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) bytes.insert(bytes.end(), buf, buf + n);
    }
  }
  out.Stop();
  ::close(master);
  ::close(slave);
  const Decoded d = DecodeStream(t, bytes);
  ASSERT_GT(d.frames.size(), static_cast<size_t>(0.15 * t.rate_hz)) << bytes.size() << " bytes";
  EXPECT_EQ(d.bad, 0);
  EXPECT_EQ(out.write_errors(), 0);
  size_t fi = 0;
  for (const auto& it : t.items) {
    if (it.kind != RigItem::Kind::kField || it.source == kRigConstSource) continue;
    const double count = (it.hi - it.lo) / std::abs(static_cast<double>(it.code_hi - it.code_lo));
    for (const auto& f : d.frames) EXPECT_LE(std::abs(f[fi] - expect[fi]), count) << RigSourceName(it.source);
    ++fi;
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, RigPty,
                         ::testing::Values("smc3.yaml", "flypt-motion4sim.yaml", "esp32-rotary-stewart.yaml"),
                         [](const auto& info) {
                           std::string n = info.param;
                           return n.substr(0, n.find_first_of("-."));
                         });

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadTemplate {
  const char* name;
  const char* yaml;
  const char* expect;
};
void PrintTo(const BadTemplate& b, std::ostream* os) { *os << b.name; }
class RigBadTemplate : public ::testing::TestWithParam<BadTemplate> {};
TEST_P(RigBadTemplate, IsAOneLineErrorNamingFileLineAndKey) {
  testing::TempDir dir;
  const std::string f = dir / "t.yaml";
  testing::WriteFile(f, GetParam().yaml);
  const std::string e = ErrorOf([&] { LoadRigTemplate(f, Moog()); });
  EXPECT_NE(e.find(f), std::string::npos) << e;
  EXPECT_NE(e.find(GetParam().expect), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}
INSTANTIATE_TEST_SUITE_P(
    All, RigBadTemplate,
    ::testing::Values(
        BadTemplate{"bits_over_bytes", "name: x\nframe:\n  - {field: leg1, bits: 12, bytes: 1}\n",
                    "12 bits do not fit in 1 byte"},
        BadTemplate{"codes_over_bits", "name: x\nframe:\n  - {field: roll, bits: 10, codes: [0, 2047]}\n",
                    "does not fit in 10 bits"},
        BadTemplate{"const_over_bits", "name: x\nframe:\n  - {field: const, bits: 8, value: 256}\n",
                    "does not fit in 8 bits"},
        BadTemplate{"bad_byte", "name: x\nframe:\n  - bytes: [0x1FF]\n", "is not a byte"},
        BadTemplate{"unknown_source", "name: x\nframe:\n  - {field: leg7, bits: 8}\n", "unknown source 'leg7'"},
        BadTemplate{"unknown_key", "name: x\nframe:\n  - {field: leg1, bits: 8, scale: 2}\n", "scale"},
        BadTemplate{"checksum_range", "name: x\nframe:\n  - bytes: [1]\n  - {checksum: xor8, from: 0, to: 5}\n",
                    "checksum range"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PlatformUrl, BadUrlsAreOneLineErrors) {
  const std::pair<std::string, std::string> cases[] = {
      {"tcp://1.2.3.4:5", "unknown scheme 'tcp'"},
      {"moog6dof2000e://127.0.0.1", "needs heave=e11 or heave=e16"},
      {"moog6dof2000e://127.0.0.1?heave=e12", "heave 'e12'"},
      {"moog6dof2000e://base.local?heave=e16", "not an IPv4 address"},
      {"udp://127.0.0.1?format=rigs/smc3.yaml", "needs ADDR:PORT"},
      {"udp://127.0.0.1:70000?format=rigs/smc3.yaml", "port '70000'"},
      {"serial:///dev/ttyUSB0?format=rigs/nope.yaml", "format file 'rigs/nope.yaml' not found"},
      {"serial:///dev/ttyUSB0?format=rigs/smc3.yaml&parity=odd", "unknown query key 'parity'"},
  };
  for (const auto& [url, expect] : cases) {
    const std::string e = ErrorOf([&] { ParsePlatformUrl(url); });
    EXPECT_NE(e.find("--platform-out '" + url + "'"), std::string::npos) << e;
    EXPECT_NE(e.find(expect), std::string::npos) << e;
  }
  const auto m = ParsePlatformUrl("moog6dof2000e://10.0.0.5?heave=e11");
  EXPECT_EQ(m.port, moog::kBasePort);
  EXPECT_EQ(m.heave, moog::Heave::kE11);
  const auto s = ParsePlatformUrl("serial:///dev/ttyUSB0?baud=250000&format=rigs/smc3.yaml");
  EXPECT_EQ(s.device, "/dev/ttyUSB0");
  EXPECT_EQ(s.baud, 250000);
}

TEST(RigOutputErrors, AMissingDeviceAndANonTtyAreOneLine) {
  const auto plat = Moog();
  const std::string e1 =
      ErrorOf([&] { RigOutput o(ParsePlatformUrl("serial:///nonexistent/tty?format=rigs/smc3.yaml"), plat, 0.01); });
  EXPECT_NE(e1.find("serial:///nonexistent/tty: cannot open"), std::string::npos) << e1;
  const std::string e2 =
      ErrorOf([&] { RigOutput o(ParsePlatformUrl("serial:///dev/null?format=rigs/smc3.yaml"), plat, 0.01); });
  EXPECT_NE(e2.find("not a serial device"), std::string::npos) << e2;
}

}  // namespace
}  // namespace cybercue::drivers
