#pragma once
// Argument checks shared by the ops: each throws heatnet::Error naming the op and the shapes.
#include <cstdint>
#include <string>

#include "heatnet/error.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops::detail {

[[noreturn]] inline void fail(const char* op, const std::string& what) { throw Error(std::string(op) + ": " + what); }

inline void require_f32(const Tensor& t, const char* op, const char* name) {
  if (!t.defined()) fail(op, std::string(name) + " is undefined");
  if (t.dtype() != DType::F32)
    fail(op, std::string(name) + " must be f32, got " + dtype_name(t.dtype()));
}

inline void require_same_shape(const Tensor& a, const Tensor& b, const char* op, const char* an, const char* bn) {
  if (a.shape() != b.shape())
    fail(op, std::string(an) + " " + shape_string(a.shape()) + " and " + bn + " " + shape_string(b.shape()) +
                 " must have the same shape");
}

// NC... layout: batch, channels and the product of the remaining (spatial) dimensions.
struct NCInner {
  uint64_t n = 0, c = 0, inner = 0;
};
inline NCInner nc_inner(const Tensor& t, const char* op, const char* name = "input") {
  if (t.rank() < 2) fail(op, std::string(name) + " must be [N, C, ...], got " + shape_string(t.shape()));
  NCInner d{static_cast<uint64_t>(t.dim(0)), static_cast<uint64_t>(t.dim(1)), 1};
  for (int i = 2; i < t.rank(); ++i) d.inner *= static_cast<uint64_t>(t.dim(i));
  return d;
}

inline void require_nchw(const Tensor& t, const char* op, const char* name = "input") {
  require_f32(t, op, name);
  if (t.rank() != 4) fail(op, std::string(name) + " must be NCHW (rank 4), got " + shape_string(t.shape()));
}

// A per-channel parameter: [C] or [1, C, 1, 1].
inline void require_channel_vector(const Tensor& p, uint64_t c, const char* op, const char* name) {
  require_f32(p, op, name);
  bool ok = static_cast<uint64_t>(p.numel()) == c &&
            (p.rank() == 1 || (p.rank() >= 2 && p.dim(0) == 1 && static_cast<uint64_t>(p.dim(1)) == c));
  if (!ok) fail(op, std::string(name) + " must be [" + std::to_string(c) + "] or [1, " + std::to_string(c) +
                        ", 1, 1], got " + shape_string(p.shape()));
}

// llvmpipe silently ends an invocation's loops after 65,535 iterations in total; ops keep every
// invocation at or below this many (ARCHITECTURE.md, Shaders) and refuse where they cannot.
constexpr uint64_t kMaxLoopTrips = 32768;
inline void require_loop_trips(uint64_t trips, const char* op, const std::string& what) {
  if (trips > kMaxLoopTrips)
    fail(op, what + " needs up to " + std::to_string(trips) + " loop iterations in one invocation, more than the " +
                 std::to_string(kMaxLoopTrips) + " llvmpipe's loop limit allows");
}

}  // namespace heatnet::ops::detail
