#include "heatnet/ops/image_filters.hpp"

#include <bit>
#include <cmath>

#include "launch.hpp"
#include "ops/op_checks.hpp"

namespace heatnet::ops {
namespace {

struct Push {
  uint32_t W, H, count;
  int32_t radius;
  uint32_t border;
};

Tensor run(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border, bool adjoint, const char* op) {
  detail::check_dtype(x, DType::F32, op, "input");
  detail::check_rank(x, 4, op, "input");
  detail::require(taps.size() % 2 == 1, op, "the filter needs an odd number of taps, got " + std::to_string(taps.size()));
  // Taps are written by recorded fills, not an upload: an upload into recycled memory would
  // wait on the host for the memory's last GPU use.
  Tensor k(detail::device_of(x), {int64_t(taps.size())});
  for (size_t i = 0; i < taps.size(); ++i)
    detail::stream_of(x).fill(k.span().sub(i * 4, 4), std::bit_cast<uint32_t>(taps[i]));
  {  // filter1d.comp: 2r + 1 taps, each folding into the line (reflect-101) up to r / (L - 1) + 1
     // times; the adjoint adds the border outputs' folded taps (about r^2 a border).
    const uint64_t r = taps.size() / 2, L = uint64_t(axis == Axis::Y ? x.dim(2) : x.dim(3));
    const uint64_t folds = border == Border::Reflect101 && L > 1 ? r / (L - 1) + 2 : 1;
    const uint64_t trips = adjoint ? (2 * r + 1) + (border == Border::Zero ? 0 : 2 * r * (r + 1) * folds)
                                   : (2 * r + 1) * folds;
    detail::require(trips <= detail::kMaxLoopTrips, op,
                    std::to_string(taps.size()) + " taps on lines of " + std::to_string(L) + " need up to " +
                        std::to_string(trips) + " loop iterations in one invocation, more than the " +
                        std::to_string(detail::kMaxLoopTrips) + " llvmpipe's loop limit allows");
  }
  Tensor out(detail::device_of(x), x.shape());
  static const char* names[2][2] = {{"image_filters/filter_x", "image_filters/filter_y"},
                                    {"image_filters/filter_x_adjoint", "image_filters/filter_y_adjoint"}};
  detail::for_pieces(x.dim(0), detail::batch_rows(op, {&x}), [&](int64_t b, int64_t e) {
    Tensor xs = x.slice_rows(b, e), os = out.slice_rows(b, e);
    Push push{detail::u32(x.dim(3)), detail::u32(x.dim(2)), detail::u32(xs.numel()), int32_t(taps.size() / 2),
              uint32_t(border)};
    detail::launch(x, names[adjoint][axis == Axis::Y], {xs.span(), k.span(), os.span()}, push, uint64_t(xs.numel()));
  });
  return out;
}

std::vector<float> to_float(const std::vector<double>& v) { return {v.begin(), v.end()}; }
Axis other(Axis a) { return a == Axis::X ? Axis::Y : Axis::X; }

const std::vector<float> kSobelDeriv{-1, 0, 1}, kSobelSmooth{1, 2, 1}, kCentral{-0.5f, 0, 0.5f};

}  // namespace

Tensor filter1d(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border) {
  return run(x, taps, axis, border, false, "filter1d");
}
Tensor filter1d_adjoint(const Tensor& g, const std::vector<float>& taps, Axis axis, Border border) {
  return run(g, taps, axis, border, true, "filter1d_adjoint");
}

std::vector<double> gaussian_kernel(int ksize, double sigma) {
  if (ksize <= 0 || ksize % 2 == 0) throw Error("gaussian_kernel: ksize must be odd and positive, got " + std::to_string(ksize));
  static const std::vector<double> fixed[4] = {
      {1.0},
      {0.25, 0.5, 0.25},
      {0.0625, 0.25, 0.375, 0.25, 0.0625},
      {0.03125, 0.109375, 0.21875, 0.28125, 0.21875, 0.109375, 0.03125}};
  if (sigma <= 0 && ksize <= 7) return fixed[ksize / 2];
  if (sigma <= 0) sigma = 0.3 * ((ksize - 1) * 0.5 - 1) + 0.8;
  std::vector<double> k(static_cast<size_t>(ksize));
  double scale = -0.5 / (sigma * sigma), total = 0;
  for (int i = 0; i < ksize; ++i) {
    double d = i - (ksize - 1) * 0.5;
    total += k[size_t(i)] = std::exp(scale * d * d);
  }
  for (double& v : k) v /= total;
  return k;
}

Tensor gaussian_blur(const Tensor& x, int ksize, double sigma, Border border) {
  auto k = to_float(gaussian_kernel(ksize, sigma));
  return filter1d(filter1d(x, k, Axis::X, border), k, Axis::Y, border);
}
Tensor gaussian_blur_backward(const Tensor& g, int ksize, double sigma, Border border) {
  auto k = to_float(gaussian_kernel(ksize, sigma));
  return filter1d_adjoint(filter1d_adjoint(g, k, Axis::Y, border), k, Axis::X, border);
}

Tensor sobel(const Tensor& x, Axis axis, Border border) {
  return filter1d(filter1d(x, kSobelSmooth, other(axis), border), kSobelDeriv, axis, border);
}
Tensor sobel_backward(const Tensor& g, Axis axis, Border border) {
  return filter1d_adjoint(filter1d_adjoint(g, kSobelDeriv, axis, border), kSobelSmooth, other(axis), border);
}

Tensor central_difference(const Tensor& x, Axis axis, Border border) { return filter1d(x, kCentral, axis, border); }
Tensor central_difference_backward(const Tensor& g, Axis axis, Border border) {
  return filter1d_adjoint(g, kCentral, axis, border);
}

}  // namespace heatnet::ops
