// Check that scripts/sanitizers/tsan.supp does not hide a race in cybercue-style
// code inside an LCM callback: with the suppressions TSan still reports the
// unsynchronised ++shared (H::f vs the publishing thread). Not compiled by the build:
//   g++ -O1 -g -fsanitize=thread tsan_lcm_race_check.cpp $(pkg-config --cflags --libs lcm)
//   TSAN_OPTIONS=suppressions=tsan.supp ./a.out   -> WARNING: ThreadSanitizer: data race
#include <lcm/lcm-cpp.hpp>
#include <thread>
#include <cstdio>
int shared = 0;  // written by the LCM callback and by another thread, unsynchronised
struct H {
  void f(const lcm::ReceiveBuffer*, const std::string&) { ++shared; }
};
int main() {
  lcm::LCM l("memq://");
  H h;
  l.subscribe("X", &H::f, &h);
  std::thread t([&] {
    for (int i = 0; i < 100; ++i) {
      ++shared;
      l.publish("X", "ab", 2);
    }
  });
  for (int i = 0; i < 100; ++i) l.handleTimeout(10);
  t.join();
  std::printf("%d\n", shared);
}
