#pragma once
// Output templates for hobby and DIY rigs (config/rigs/*.yaml): one frame of
// bytes per output sample, encoding the six legs or the pose.
//
//   name: SMC3                 # for messages
//   baud: 500000               # serial:// default (the URL's baud= overrides)
//   rate_hz: 100               # frames per second, (0, 2000]
//   byte_order: big | little   # of every multi-byte field
//   frame:                     # the items in order
//     - bytes: [0x5B, 0x41]    # literal framing bytes (0..255)
//     - field: leg1            # leg1..leg6 (m), x y z (m), roll pitch yaw (rad), const
//       bits: 10               # code width, 1..32; codes 0 .. 2^bits - 1
//       bytes: 2               # bytes on the wire, >= ceil(bits / 8) (default that)
//       range: [lo, hi]        # value mapped to codes[0] .. codes[1], linear, clamped;
//                              #   legs default to the platform's [leg_min, leg_max],
//                              #   pose fields to its envelope
//       codes: [0, 1023]       # optional, default [0, 2^bits - 1]
//       value: 0x7FFFFF        # const only: the code sent
//     - checksum: xor8 | sum8  # one byte over frame bytes [from, to)
//       from: 2                # default 0
//       to: 14                 # default: every byte before the checksum
//
//   code = round(codes[0] + (v - lo) / (hi - lo) * (codes[1] - codes[0])),
//   clamped to [min(codes), max(codes)].
// A template whose codes do not fit its bits, or whose bits do not fit its
// bytes, is an InputError naming the file, line and key.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "cybercue/platform/platform_config.h"

namespace cybercue::drivers {

struct RigItem {
  enum class Kind { kBytes, kField, kChecksum } kind = Kind::kBytes;
  std::vector<uint8_t> literal;  // kBytes
  // kField: source 0..5 legs, 6..11 pose (x y z roll pitch yaw), 12 const.
  int source = 0;
  int bits = 8, width = 1;
  double lo = 0, hi = 1;
  int64_t code_lo = 0, code_hi = 255;
  uint32_t const_code = 0;
  bool xor_sum = true;    // kChecksum: xor8 (true) or sum8
  int from = 0, to = -1;  // kChecksum byte range [from, to)
};

struct RigTemplate {
  std::string file, name;
  int baud = 115200;
  double rate_hz = 100.0;
  bool little_endian = false;
  std::vector<RigItem> items;
  size_t frame_bytes = 0;
};

inline constexpr int kRigConstSource = 12;
// "leg1".."leg6", "x".."yaw", "const".
const char* RigSourceName(int source);

RigTemplate LoadRigTemplate(const std::string& file, const platform::PlatformConfig& platform);

// One frame for legs l (m) and pose q (m, rad). Returns the bytes written
// (frame_bytes), 0 if cap is too small. No allocation, no locks.
size_t EncodeRigFrame(const RigTemplate& t, const double* legs, const double* pose, uint8_t* out, size_t cap) noexcept;

// The code of field item i (as encoded) and the value it stands for:
// for tests and for reading a frame back.
int64_t RigFieldCode(const RigItem& f, double value) noexcept;
double RigCodeValue(const RigItem& f, int64_t code) noexcept;

}  // namespace cybercue::drivers
