#pragma once
// Double-precision CPU convolution (NCHW, PyTorch semantics): the oracle for every conv2d
// path. Direct loops; only for the small shapes tests use.
#include <cstdint>
#include <vector>

namespace heatnet::test {

struct ConvShape {
  int N, C, H, W, K, R, S;
  int sh = 1, sw = 1, ph = 0, pw = 0, dh = 1, dw = 1;
  int P() const { return (H + 2 * ph - dh * (R - 1) - 1) / sh + 1; }
  int Q() const { return (W + 2 * pw - dw * (S - 1) - 1) / sw + 1; }
  size_t x_size() const { return size_t(N) * C * H * W; }
  size_t w_size() const { return size_t(K) * C * R * S; }
  size_t y_size() const { return size_t(N) * K * P() * Q(); }
};

// Calls f(x_index, w_index, y_index) for every product term of the convolution sum.
template <class F>
void for_each_conv_term(const ConvShape& s, F&& f) {
  const int P = s.P(), Q = s.Q();
  for (int n = 0; n < s.N; ++n)
    for (int k = 0; k < s.K; ++k)
      for (int p = 0; p < P; ++p)
        for (int q = 0; q < Q; ++q)
          for (int c = 0; c < s.C; ++c)
            for (int r = 0; r < s.R; ++r) {
              int h = p * s.sh - s.ph + r * s.dh;
              if (h < 0 || h >= s.H) continue;
              for (int t = 0; t < s.S; ++t) {
                int v = q * s.sw - s.pw + t * s.dw;
                if (v < 0 || v >= s.W) continue;
                size_t xi = ((size_t(n) * s.C + c) * s.H + h) * s.W + v;
                size_t wi = ((size_t(k) * s.C + c) * s.R + r) * s.S + t;
                size_t yi = ((size_t(n) * s.K + k) * P + p) * Q + q;
                f(xi, wi, yi);
              }
            }
}

inline std::vector<double> ref_conv_forward(const ConvShape& s, const std::vector<double>& x,
                                            const std::vector<double>& w, const std::vector<double>* bias) {
  std::vector<double> y(s.y_size(), 0.0);
  if (bias) {
    const size_t pq = size_t(s.P()) * s.Q();
    for (size_t i = 0; i < y.size(); ++i) y[i] = (*bias)[(i / pq) % size_t(s.K)];
  }
  for_each_conv_term(s, [&](size_t xi, size_t wi, size_t yi) { y[yi] += x[xi] * w[wi]; });
  return y;
}

inline std::vector<double> ref_conv_grad_input(const ConvShape& s, const std::vector<double>& dy,
                                               const std::vector<double>& w) {
  std::vector<double> dx(s.x_size(), 0.0);
  for_each_conv_term(s, [&](size_t xi, size_t wi, size_t yi) { dx[xi] += dy[yi] * w[wi]; });
  return dx;
}

inline std::vector<double> ref_conv_grad_weight(const ConvShape& s, const std::vector<double>& dy,
                                                const std::vector<double>& x) {
  std::vector<double> dw(s.w_size(), 0.0);
  for_each_conv_term(s, [&](size_t xi, size_t wi, size_t yi) { dw[wi] += dy[yi] * x[xi]; });
  return dw;
}

inline std::vector<double> ref_conv_grad_bias(const ConvShape& s, const std::vector<double>& dy) {
  std::vector<double> db(size_t(s.K), 0.0);
  const size_t pq = size_t(s.P()) * s.Q();
  for (size_t i = 0; i < dy.size(); ++i) db[(i / pq) % size_t(s.K)] += dy[i];
  return db;
}

}  // namespace heatnet::test
