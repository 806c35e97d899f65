// Why the GCC sanitizer build has -fno-sanitize=vptr (top-level CMakeLists.txt):
// LCM alone, no cybercue code. One untyped member-function subscription, one
// message over memq://.
//   g++ -O1 -g gcc_vptr_lcm_repro.cpp $(pkg-config --cflags --libs lcm)            -> n=1
//   g++ -O1 -g -fsanitize=vptr gcc_vptr_lcm_repro.cpp $(pkg-config ... lcm)        -> SIGSEGV
//   g++ -O1 -g -fsanitize=address,undefined ...                                     -> "member access
//       within misaligned address 0x000000000001 for type LCMMHUntypedSubscription" (lcm-cpp-impl.hpp:108)
//   clang++-16 -O1 -g -fsanitize=address,undefined ...                              -> n=1, no report
// (GCC 12.2, liblcm-dev 1.3.1, Debian 12.) In the suite the same report came from
// every test that receives over LCM. Not compiled by the build.
#include <lcm/lcm-cpp.hpp>

#include <cstdio>

struct H {
  int n = 0;
  void f(const lcm::ReceiveBuffer*, const std::string&) { ++n; }
};

int main() {
  lcm::LCM l("memq://");
  H h;
  l.subscribe("X", &H::f, &h);
  l.publish("X", "ab", 2);
  l.handleTimeout(100);
  std::printf("n=%d\n", h.n);
}
