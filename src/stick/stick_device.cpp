#include "cybercue/stick/stick_device.h"

#include <cctype>
#include <cstring>

#include "cybercue/error.h"

namespace cybercue::stick {

SdlJoystickSubsystem::SdlJoystickSubsystem() {
  // Hints first: the background-events one is read when axis values arrive,
  // the auto-update one by SDL_PumpEvents on whatever thread runs it.
  SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
  SDL_SetHint(SDL_HINT_AUTO_UPDATE_JOYSTICKS, "0");
  if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0)
    throw InputError(std::string("stick: SDL cannot start its joystick subsystem: ") + SDL_GetError());
  SDL_JoystickEventState(SDL_IGNORE);
}

SdlJoystickSubsystem::~SdlJoystickSubsystem() { SDL_QuitSubSystem(SDL_INIT_JOYSTICK); }

std::string GuidString(int device_index) {
  char buf[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(device_index), buf, sizeof buf);
  return buf;
}

std::string GuidString(SDL_Joystick* j) {
  char buf[33];
  SDL_JoystickGetGUIDString(SDL_JoystickGetGUID(j), buf, sizeof buf);
  return buf;
}

std::string DescribeJoysticks() {
  SDL_JoystickUpdate();
  SDL_LockJoysticks();
  struct Unlock {
    ~Unlock() { SDL_UnlockJoysticks(); }
  } unlock;
  const int n = SDL_NumJoysticks();
  if (n <= 0) return "SDL sees no joystick";
  std::string s = "SDL sees " + std::to_string(n) + ":";
  for (int i = 0; i < n; ++i) {
    const char* name = SDL_JoystickNameForIndex(i);
    s += std::string(i ? ", '" : " '") + (name ? name : "?") + "' (GUID " + GuidString(i);
    // The axis count needs the device open; a device we cannot open is listed
    // without it.
    if (SDL_Joystick* j = SDL_JoystickOpen(i)) {
      s += ", " + std::to_string(SDL_JoystickNumAxes(j)) + " axes";
      SDL_JoystickClose(j);
    }
    s += ")";
  }
  return s;
}

bool IsGuid(const std::string& device) noexcept {
  if (device.size() != 32) return false;
  for (const char c : device)
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  return true;
}

namespace {

char Lower(char c) noexcept { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

bool ContainsNoCase(const char* hay, const char* needle) noexcept {
  if (!*needle) return true;
  for (; *hay; ++hay) {
    const char* h = hay;
    const char* n = needle;
    while (*h && *n && Lower(*h) == Lower(*n)) ++h, ++n;
    if (!*n) return true;
  }
  return false;
}

}  // namespace

bool DeviceMatches(const char* device, bool is_guid, int device_index) noexcept {
  if (!device || !*device) return true;
  if (is_guid) {
    char buf[33];
    SDL_JoystickGetGUIDString(SDL_JoystickGetDeviceGUID(device_index), buf, sizeof buf);
    for (int i = 0; i < 32; ++i)
      if (Lower(buf[i]) != Lower(device[i])) return false;
    return buf[32] == '\0';
  }
  const char* name = SDL_JoystickNameForIndex(device_index);
  return name && ContainsNoCase(name, device);
}

int FindJoystick(const char* device, bool is_guid) noexcept {
  // SDL's lock keeps the name strings alive while we compare them: a virtual
  // joystick detached from another thread frees its name at once.
  SDL_LockJoysticks();
  int found = -1;
  const int n = SDL_NumJoysticks();
  for (int i = 0; i < n && found < 0; ++i)
    if (DeviceMatches(device, is_guid, i)) found = i;
  SDL_UnlockJoysticks();
  return found;
}

}  // namespace cybercue::stick
