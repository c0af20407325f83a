// Catch2 main for every test executable. The suite runs with HEATNET_VALIDATE=1: validation
// messages throw at the next sync, and any left unreported fail the run here.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cstdio>

#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/stream.hpp"

namespace {
// Drains the global device after each test case so its messages belong to that case.
struct ValidationListener : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testCaseEnded(const Catch::TestCaseStats& stats) override {
    (void)stats;
    auto* device = heatnet::gpu::Device::global_if_created();
    if (!device) return;
    try {
      device->stream().sync();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "validation after '%s': %s\n", stats.testInfo.name.c_str(), e.what());
      ++failures;
    }
  }
  static inline int failures = 0;
};
}  // namespace
CATCH_REGISTER_LISTENER(ValidationListener)

int main(int argc, char** argv) {
  int result = Catch::Session().run(argc, argv);
  if (ValidationListener::failures) {
    std::fprintf(stderr, "%d test case(s) left Vulkan validation messages\n", ValidationListener::failures);
    return result ? result : 1;
  }
  return result;
}
