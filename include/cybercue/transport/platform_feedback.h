#pragma once
// The platform_feedback_t message (msg/platform_feedback_t.lcm), plain: a
// motion base's feedback packet as the host's tick took it, for the host's
// LCM log (CYBERCUE_PLATFORM_FEEDBACK). Units as in the .lcm file (pose
// angles in degrees, dof as the base sent them).
#include <cstdint>

namespace cybercue::transport {

inline constexpr const char* kPlatformFeedbackChannel = "CYBERCUE_PLATFORM_FEEDBACK";

struct PlatformFeedbackMsg {
  int64_t utime = 0, seq = 0, arrival_utime = 0;
  int32_t output = 0;
  int32_t state = 0;
  uint32_t state_word = 0, fault_word = 0, io_word = 0;  // int32 on the wire, bit for bit
  double pose[6] = {0, 0, 0, 0, 0, 0};                   // m, deg (cybercue frame)
  double dof[6] = {0, 0, 0, 0, 0, 0};                    // rad, m (the base's order and frame)
  int32_t driver_state = 0, driver_fault = 0;
  bool operator==(const PlatformFeedbackMsg&) const = default;
};

// Encoded size or -1 if buf is too small (kMaxEncoded bytes suffice).
// No allocation: the host's writer thread calls it.
int Encode(const PlatformFeedbackMsg& m, void* buf, int size);
bool Decode(const void* buf, int size, PlatformFeedbackMsg& m);

}  // namespace cybercue::transport
