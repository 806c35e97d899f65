#pragma once
// A recorded stick: u[k] (rad, roll-equivalent) played one sample per tick,
// the one source of recorded input for replay, `host --stick FILE`, the
// Python module and the tests, so that host and replay fly the same numbers.
// Outside the recording (k < 0 or k >= size) it gives 0: a released, centred
// stick, never a held deflection.
#include <cstddef>
#include <utility>
#include <vector>

#include "cybercue/task/stick_source.h"

namespace cybercue::task {

class RecordedStick final : public StickSource {
 public:
  explicit RecordedStick(std::vector<double> u) : u_(std::move(u)) {}
  void Reset() override {}
  // Runs in the tick: no allocation, no locks, no blocking.
  double Next(const Observation& obs) noexcept override {
    return (obs.k >= 0 && static_cast<size_t>(obs.k) < u_.size()) ? u_[static_cast<size_t>(obs.k)] : 0.0;
  }
  size_t size() const noexcept { return u_.size(); }

 private:
  std::vector<double> u_;
};

}  // namespace cybercue::task
