#pragma once
// The newest value of a small plain struct, handed from one writer thread to
// readers without locks: a single-writer seqlock (like rt/latest_sample.h,
// generic). The payload lives in relaxed atomic words, so a torn read is
// detected by the version check, never undefined behaviour. Write never
// blocks; Read retries only while a write is in progress and gives up after a
// bounded number of attempts, reporting failure.
// Write and Read: no allocation, no locks.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace cybercue::display {

template <class T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue holds plain data only");
  static constexpr size_t kWords = (sizeof(T) + 7) / 8;

 public:
  // Writer (one thread only).
  void Write(const T& v) noexcept {
    uint64_t buf[kWords] = {};
    std::memcpy(buf, &v, sizeof(T));
    const uint64_t ver = version_.load(std::memory_order_relaxed);
    version_.store(ver + 1, std::memory_order_relaxed);  // odd: writing
    std::atomic_thread_fence(std::memory_order_release);
    for (size_t i = 0; i < kWords; ++i) words_[i].store(buf[i], std::memory_order_relaxed);
    version_.store(ver + 2, std::memory_order_release);
  }

  // Reader. False (out untouched) when nothing was ever written or every
  // attempt overlapped a write.
  bool Read(T& out) const noexcept {
    for (int attempt = 0; attempt < 64; ++attempt) {
      const uint64_t v0 = version_.load(std::memory_order_acquire);
      if (v0 == 0) return false;
      if (v0 & 1) continue;
      uint64_t buf[kWords];
      for (size_t i = 0; i < kWords; ++i) buf[i] = words_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (version_.load(std::memory_order_relaxed) == v0) {
        std::memcpy(&out, buf, sizeof(T));
        return true;
      }
    }
    return false;
  }
  // Number of writes so far (a reader can tell a new value from the last one).
  uint64_t writes() const noexcept { return version_.load(std::memory_order_acquire) / 2; }

 private:
  std::atomic<uint64_t> version_{0};
  std::array<std::atomic<uint64_t>, kWords> words_{};
};

}  // namespace cybercue::display
