#pragma once
// What the codecs (lcm_codec.cpp, dds_codec.cpp) build their field lists
// from. A codec writes each message's fields once, as
//   void Fields(Is<Msg> auto& m, Is<Wire> auto& w, auto f) { f(m.a, w.a), ...; }
// and runs that list with kOut (mirror -> wire type) or kIn (wire type ->
// mirror). Private to transport; no allocation beyond std::string's.
#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace cybercue::transport::field_copy {

// Is<T>: T or const T (a field list serves both directions).
template <typename A, typename T>
concept Is = std::same_as<std::remove_const_t<A>, T>;

// One field. Both sides are of one type (no silent narrowing), arrays of one
// length, except uint32 words, carried bit for bit in int32 fields.
template <typename T>
void Copy(const T& from, T& to) {
  to = from;
}
template <typename T, size_t N>
void Copy(const T (&from)[N], T (&to)[N]) {
  for (size_t i = 0; i < N; ++i) to[i] = from[i];
}
template <typename T, size_t N>
void Copy(const T (&from)[N], std::array<T, N>& to) {
  for (size_t i = 0; i < N; ++i) to[i] = from[i];
}
template <typename T, size_t N>
void Copy(const std::array<T, N>& from, T (&to)[N]) {
  for (size_t i = 0; i < N; ++i) to[i] = from[i];
}
inline void Copy(const uint32_t& from, int32_t& to) { std::memcpy(&to, &from, sizeof to); }
inline void Copy(const int32_t& from, uint32_t& to) { std::memcpy(&to, &from, sizeof to); }

inline constexpr auto kOut = [](const auto& mirror, auto& wire) { Copy(mirror, wire); };
inline constexpr auto kIn = [](auto& mirror, const auto& wire) { Copy(wire, mirror); };

}  // namespace cybercue::transport::field_copy
