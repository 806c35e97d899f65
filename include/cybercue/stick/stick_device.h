#pragma once
// The SDL2 side of the stick: keeping the joystick subsystem up, listing what
// SDL sees and choosing the device a profile names. Used by StickReader and
// the calibration; not per sample.
#include <string>

#include <SDL.h>

namespace cybercue::stick {

// Holds SDL's joystick subsystem (SDL_InitSubSystem(SDL_INIT_JOYSTICK); SDL
// reference-counts it, so this composes with the caller's own SDL_Init).
// Before initialising it sets two hints the pilot station needs:
//   SDL_JOYSTICK_ALLOW_BACKGROUND_EVENTS=1 -- otherwise SDL drops axis motion
//     away from centre while a window exists without keyboard focus (the
//     cockpit's window behind an operator's terminal, any dummy-driver window);
//   SDL_AUTO_UPDATE_JOYSTICKS=0 and joystick events ignored -- the reader
//     thread is then the only caller of SDL_JoystickUpdate, the main thread's
//     SDL_PollEvent never takes SDL's joystick lock, and no joystick events are
//     pushed into (or allocated in) SDL's event queue.
// Throws InputError with SDL_GetError() when the subsystem cannot start.
class SdlJoystickSubsystem {
 public:
  SdlJoystickSubsystem();
  ~SdlJoystickSubsystem();
  SdlJoystickSubsystem(const SdlJoystickSubsystem&) = delete;
  SdlJoystickSubsystem& operator=(const SdlJoystickSubsystem&) = delete;
};

// SDL's GUID string of a device index / open joystick (32 lowercase hex digits).
std::string GuidString(int device_index);
std::string GuidString(SDL_Joystick* j);

// "SDL sees no joystick" or "SDL sees 2: 'A' (GUID 0300..., 4 axes), 'B' (...)".
// Updates SDL's device list first.
std::string DescribeJoysticks();

// True when `device` (a profile's device string) is a GUID: 32 hex digits.
bool IsGuid(const std::string& device) noexcept;
// Whether the device at `device_index` matches `device` ("" matches any).
// Call with SDL_LockJoysticks() held when another thread may detach devices.
// Allocation-free: the reader calls it while scanning for a replugged stick.
bool DeviceMatches(const char* device, bool is_guid, int device_index) noexcept;
// The first device index matching, or -1. Allocation-free; holds SDL's
// joystick lock while it compares names (only while scanning for a device).
int FindJoystick(const char* device, bool is_guid) noexcept;

}  // namespace cybercue::stick
