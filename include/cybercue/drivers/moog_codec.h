#pragma once
// The Moog 6DOF2000E Ethernet interface (CDS7237) in DOF mode: the byte
// layout of its two UDP packets, big-endian throughout.
//
//   command  (host -> base port 991), 32 bytes:
//     u32 motion command word, f32 roll, pitch, heave, surge, yaw, lateral
//     (rad, m), u32 spare = 0
//   feedback (base -> the command's sender), 40 bytes:
//     u32 latched fault word, u32 discrete-IO word, u32 machine-state word,
//     the same six f32, u32 spare
//   machine state = low nibble of the state word; mode = bits 5-6 (0x20 = DOF).
//   heave is positive down: E11 firmware puts 0 at settled and neutral at
//   -0.2286 m, E16 firmware puts 0 at neutral.
//
// The pose conversion maps cybercue's pose (x fwd, y right, z down,
// displacement from neutral, m and rad; R = Rz Ry Rx) to the base's DOF
// order. Everything here is pure and allocation-free (usable in the tick).
#include <array>
#include <cstddef>
#include <cstdint>

#include "cybercue/washout/aircraft_motion.h"

namespace cybercue::drivers::moog {

inline constexpr uint16_t kBasePort = 991;
inline constexpr size_t kCommandBytes = 32;
inline constexpr size_t kFeedbackBytes = 40;
inline constexpr double kE11NeutralHeave = -0.2286;  // m, E11: heave of neutral (0 = settled)

// Motion command words.
enum class Command : uint32_t {
  kDisable = 220,
  kPark = 210,
  kEngage = 180,
  kStart = 175,
  kDofMode = 170,
  kReset = 160,
  kInhibit = 150,
  kNewPosition = 130,
};
const char* CommandName(uint32_t word);

// Machine states (low nibble of the state word).
enum class State : uint32_t {
  kPowerUp = 0,
  kIdle = 1,
  kStandby = 2,  // engaging
  kEngaged = 3,
  kParking = 7,
  kFault1 = 8,
  kFault2 = 9,
  kFault3 = 10,
  kDisabled = 11,
  kInhibited = 12,
};
const char* StateName(uint32_t state);
inline bool IsFault(State s) { return s == State::kFault1 || s == State::kFault2 || s == State::kFault3; }

inline constexpr uint32_t kStateMask = 0x0F;
inline constexpr uint32_t kModeMask = 0x60;
inline constexpr uint32_t kModeDof = 0x20;

// Latched fault bits (those the public sources name).
inline constexpr uint32_t kFaultEnvelope = 0x0002;
inline constexpr uint32_t kFaultComm = 0x0008;
inline constexpr uint32_t kFaultWatchdog = 0x0080;
inline constexpr uint32_t kFaultCmdRange = 0x0200;
inline constexpr uint32_t kFaultEstop = 0x8000;

enum class Heave { kE11, kE16 };

// The six DOF values in the base's order and units.
struct Dof {
  double roll = 0, pitch = 0, heave = 0, surge = 0, yaw = 0, lateral = 0;  // rad, m
};

struct CommandPacket {
  uint32_t word = 0;
  Dof dof;
};

struct FeedbackPacket {
  uint32_t fault = 0;  // latched fault word
  uint32_t io = 0;     // discrete-IO word
  uint32_t state_word = 0;
  Dof dof;
  State state() const { return static_cast<State>(state_word & kStateMask); }
  uint32_t mode() const { return state_word & kModeMask; }
};

// Encode/decode. Decode returns false (out untouched) for a wrong size.
void EncodeCommand(const CommandPacket& c, uint8_t (&out)[kCommandBytes]) noexcept;
bool DecodeCommand(const uint8_t* data, size_t n, CommandPacket& out) noexcept;
void EncodeFeedback(const FeedbackPacket& f, uint8_t (&out)[kFeedbackBytes]) noexcept;
bool DecodeFeedback(const uint8_t* data, size_t n, FeedbackPacket& out) noexcept;

// cybercue pose (x, y, z, roll, pitch, yaw; from neutral, z down) <-> the
// base's DOF in the given heave convention: heave = z (E16) or z - 0.2286 (E11).
Dof DofFromPose(const washout::Pose& q, Heave h) noexcept;
washout::Pose PoseFromDof(const Dof& d, Heave h) noexcept;

}  // namespace cybercue::drivers::moog
