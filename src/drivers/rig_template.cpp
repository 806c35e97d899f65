#include "cybercue/drivers/rig_template.h"

#include <algorithm>
#include <cmath>

#include "cybercue/error.h"
#include "cybercue/io/yaml_reader.h"

namespace cybercue::drivers {
namespace {

const char* kSources[13] = {"leg1", "leg2", "leg3", "leg4",  "leg5", "leg6", "x",
                            "y",    "z",    "roll", "pitch", "yaw",  "const"};

}  // namespace

const char* RigSourceName(int s) { return s >= 0 && s < 13 ? kSources[s] : "?"; }

RigTemplate LoadRigTemplate(const std::string& file, const platform::PlatformConfig& plat) {
  auto m = io::YamlMap::LoadFile(file);
  RigTemplate t;
  t.file = file;
  t.name = m.String("name");
  t.baud = static_cast<int>(m.Integer("baud", 115200, io::Range::Closed(50, 12000000)));
  t.rate_hz = m.Number("rate_hz", 100.0, {0.0, 2000.0, true, true});
  const std::string order = m.String("byte_order", "big");
  if (order != "big" && order != "little") m.Fail("byte_order", "must be big or little (got '" + order + "')");
  t.little_endian = order == "little";
  auto items = m.MapList("frame");
  if (items.empty()) m.Fail("frame", "needs at least one item");
  size_t pos = 0;
  for (auto& it : items) {
    RigItem r;
    const int n_kinds = it.Has("bytes") && !it.Has("field") ? 1 : 0;
    if (it.Has("field")) {
      r.kind = RigItem::Kind::kField;
      const std::string src = it.String("field");
      r.source = -1;
      for (int s = 0; s < 13; ++s)
        if (src == kSources[s]) r.source = s;
      if (r.source < 0) it.Fail("field", "unknown source '" + src + "' (leg1..leg6, x, y, z, roll, pitch, yaw, const)");
      r.bits = static_cast<int>(it.Integer("bits", {}, io::Range::Closed(1, 32)));
      r.width = static_cast<int>(it.Integer("bytes", (r.bits + 7) / 8, io::Range::Closed(1, 4)));
      if (r.bits > 8 * r.width)
        it.Fail("bits", std::to_string(r.bits) + " bits do not fit in " + std::to_string(r.width) + " byte(s)");
      const int64_t max_code = (int64_t{1} << r.bits) - 1;
      if (r.source == kRigConstSource) {
        const long long v = it.Integer("value");
        if (v < 0 || v > max_code)
          it.Fail("value", std::to_string(v) + " does not fit in " + std::to_string(r.bits) + " bits");
        r.const_code = static_cast<uint32_t>(v);
      } else {
        if (it.Has("range")) {
          const auto rg = it.Numbers("range", 2);
          r.lo = rg[0];
          r.hi = rg[1];
        } else if (r.source < 6) {
          r.lo = plat.geometry.leg_min;
          r.hi = plat.geometry.leg_max;
        } else if (plat.limits.has_envelope) {
          r.lo = plat.limits.lo[r.source - 6];
          r.hi = plat.limits.hi[r.source - 6];
        } else {
          it.Fail("range", "is required for a pose field when the platform file has no envelope");
        }
        if (!(r.lo < r.hi)) it.Fail("range", "must be [lo < hi]");
        r.code_lo = 0;
        r.code_hi = max_code;
        if (it.Has("codes")) {
          const auto c = it.Numbers("codes", 2);
          for (double v : c)
            if (v < 0 || v > static_cast<double>(max_code) || v != std::floor(v))
              it.Fail("codes", "code " + std::to_string(static_cast<long long>(v)) + " does not fit in " +
                                   std::to_string(r.bits) + " bits (0.." + std::to_string(max_code) + ")");
          r.code_lo = static_cast<int64_t>(c[0]);
          r.code_hi = static_cast<int64_t>(c[1]);
          if (r.code_lo == r.code_hi) it.Fail("codes", "must differ");
        }
      }
      pos += static_cast<size_t>(r.width);
    } else if (it.Has("checksum")) {
      r.kind = RigItem::Kind::kChecksum;
      const std::string k = it.String("checksum");
      if (k != "xor8" && k != "sum8") it.Fail("checksum", "must be xor8 or sum8 (got '" + k + "')");
      r.xor_sum = k == "xor8";
      r.from = static_cast<int>(it.Integer("from", 0, io::Range::Closed(0, 4096)));
      r.to = static_cast<int>(it.Integer("to", static_cast<long long>(pos), io::Range::Closed(0, 4096)));
      if (r.to > static_cast<int>(pos) || r.from >= r.to)
        it.Fail("to", "checksum range [" + std::to_string(r.from) + ", " + std::to_string(r.to) + ") must lie in the " +
                          std::to_string(pos) + " bytes before it");
      pos += 1;
    } else if (n_kinds == 1) {
      r.kind = RigItem::Kind::kBytes;
      YAML::Node list = it.Raw("bytes");
      if (!list.IsSequence() || list.size() == 0) it.Fail("bytes", "must be a non-empty list of bytes");
      for (const auto& b : list) {
        long long v = -1;
        try {
          v = b.as<long long>();
        } catch (const std::exception&) {
        }
        if (v < 0 || v > 255) it.Fail("bytes", "'" + b.Scalar() + "' is not a byte (0..255)");
        r.literal.push_back(static_cast<uint8_t>(v));
      }
      pos += r.literal.size();
    } else {
      it.Fail("field", "each frame item needs one of bytes, field, checksum");
    }
    it.Finish();
    t.items.push_back(std::move(r));
  }
  m.Finish();
  t.frame_bytes = pos;
  return t;
}

int64_t RigFieldCode(const RigItem& f, double v) noexcept {
  if (f.source == kRigConstSource) return f.const_code;
  if (!std::isfinite(v)) v = 0.5 * (f.lo + f.hi);
  const double a = (v - f.lo) / (f.hi - f.lo);
  const double c = static_cast<double>(f.code_lo) + a * static_cast<double>(f.code_hi - f.code_lo);
  const double lo = static_cast<double>(std::min(f.code_lo, f.code_hi));
  const double hi = static_cast<double>(std::max(f.code_lo, f.code_hi));
  return static_cast<int64_t>(std::llround(std::clamp(c, lo, hi)));
}

double RigCodeValue(const RigItem& f, int64_t code) noexcept {
  return f.lo + static_cast<double>(code - f.code_lo) / static_cast<double>(f.code_hi - f.code_lo) * (f.hi - f.lo);
}

size_t EncodeRigFrame(const RigTemplate& t, const double* legs, const double* pose, uint8_t* out, size_t cap) noexcept {
  if (cap < t.frame_bytes) return 0;
  size_t pos = 0;
  for (const auto& r : t.items) {
    switch (r.kind) {
      case RigItem::Kind::kBytes:
        for (uint8_t b : r.literal) out[pos++] = b;
        break;
      case RigItem::Kind::kField: {
        const double v = r.source < 6 ? legs[r.source] : r.source < 12 ? pose[r.source - 6] : 0.0;
        const auto code = static_cast<uint64_t>(RigFieldCode(r, v));
        for (int k = 0; k < r.width; ++k) {
          const int shift = t.little_endian ? 8 * k : 8 * (r.width - 1 - k);
          out[pos++] = static_cast<uint8_t>(code >> shift);
        }
        break;
      }
      case RigItem::Kind::kChecksum: {
        uint8_t s = 0;
        for (int k = r.from; k < r.to; ++k)
          s = r.xor_sum ? static_cast<uint8_t>(s ^ out[k]) : static_cast<uint8_t>(s + out[k]);
        out[pos++] = s;
        break;
      }
    }
  }
  return pos;
}

}  // namespace cybercue::drivers
