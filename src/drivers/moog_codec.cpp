#include "cybercue/drivers/moog_codec.h"

#include <bit>
#include <cstring>

namespace cybercue::drivers::moog {
namespace {

void PutU32(uint8_t* p, uint32_t v) noexcept {
  p[0] = static_cast<uint8_t>(v >> 24);
  p[1] = static_cast<uint8_t>(v >> 16);
  p[2] = static_cast<uint8_t>(v >> 8);
  p[3] = static_cast<uint8_t>(v);
}
uint32_t GetU32(const uint8_t* p) noexcept {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}
void PutF32(uint8_t* p, double v) noexcept { PutU32(p, std::bit_cast<uint32_t>(static_cast<float>(v))); }
double GetF32(const uint8_t* p) noexcept { return std::bit_cast<float>(GetU32(p)); }

void PutDof(uint8_t* p, const Dof& d) noexcept {
  PutF32(p + 0, d.roll);
  PutF32(p + 4, d.pitch);
  PutF32(p + 8, d.heave);
  PutF32(p + 12, d.surge);
  PutF32(p + 16, d.yaw);
  PutF32(p + 20, d.lateral);
}
Dof GetDof(const uint8_t* p) noexcept {
  return {GetF32(p), GetF32(p + 4), GetF32(p + 8), GetF32(p + 12), GetF32(p + 16), GetF32(p + 20)};
}

}  // namespace

const char* CommandName(uint32_t w) {
  switch (static_cast<Command>(w)) {
    case Command::kDisable:
      return "DISABLE";
    case Command::kPark:
      return "PARK";
    case Command::kEngage:
      return "ENGAGE";
    case Command::kStart:
      return "START";
    case Command::kDofMode:
      return "DOF_MODE";
    case Command::kReset:
      return "RESET";
    case Command::kInhibit:
      return "INHIBIT";
    case Command::kNewPosition:
      return "NEW_POSITION";
  }
  return "UNKNOWN";
}

const char* StateName(uint32_t s) {
  switch (static_cast<State>(s & kStateMask)) {
    case State::kPowerUp:
      return "POWER_UP";
    case State::kIdle:
      return "IDLE";
    case State::kStandby:
      return "STANDBY";
    case State::kEngaged:
      return "ENGAGED";
    case State::kParking:
      return "PARKING";
    case State::kFault1:
      return "FAULT_1";
    case State::kFault2:
      return "FAULT_2";
    case State::kFault3:
      return "FAULT_3";
    case State::kDisabled:
      return "DISABLED";
    case State::kInhibited:
      return "INHIBITED";
  }
  return "UNKNOWN";
}

void EncodeCommand(const CommandPacket& c, uint8_t (&out)[kCommandBytes]) noexcept {
  PutU32(out, c.word);
  PutDof(out + 4, c.dof);
  PutU32(out + 28, 0);
}

bool DecodeCommand(const uint8_t* data, size_t n, CommandPacket& out) noexcept {
  if (n != kCommandBytes) return false;
  out.word = GetU32(data);
  out.dof = GetDof(data + 4);
  return true;
}

void EncodeFeedback(const FeedbackPacket& f, uint8_t (&out)[kFeedbackBytes]) noexcept {
  PutU32(out, f.fault);
  PutU32(out + 4, f.io);
  PutU32(out + 8, f.state_word);
  PutDof(out + 12, f.dof);
  PutU32(out + 36, 0);
}

bool DecodeFeedback(const uint8_t* data, size_t n, FeedbackPacket& out) noexcept {
  if (n != kFeedbackBytes) return false;
  out.fault = GetU32(data);
  out.io = GetU32(data + 4);
  out.state_word = GetU32(data + 8);
  out.dof = GetDof(data + 12);
  return true;
}

Dof DofFromPose(const washout::Pose& q, Heave h) noexcept {
  Dof d;
  d.roll = q[washout::kRoll];
  d.pitch = q[washout::kPitch];
  d.yaw = q[washout::kYaw];
  d.surge = q[washout::kX];
  d.lateral = q[washout::kY];
  d.heave = q[washout::kZ] + (h == Heave::kE11 ? kE11NeutralHeave : 0.0);
  return d;
}

washout::Pose PoseFromDof(const Dof& d, Heave h) noexcept {
  washout::Pose q;
  q[washout::kX] = d.surge;
  q[washout::kY] = d.lateral;
  q[washout::kZ] = d.heave - (h == Heave::kE11 ? kE11NeutralHeave : 0.0);
  q[washout::kRoll] = d.roll;
  q[washout::kPitch] = d.pitch;
  q[washout::kYaw] = d.yaw;
  return q;
}

}  // namespace cybercue::drivers::moog
