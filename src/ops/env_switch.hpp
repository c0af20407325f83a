#pragma once
// The HEATNET_*_LEGACY switches that bring back an older kernel for before/after benchmarks and
// bit-comparison tests: on when set to anything but "" or "0".
#include <cstdlib>
#include <cstring>

namespace heatnet::ops::detail {

inline bool env_switch(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

}  // namespace heatnet::ops::detail
