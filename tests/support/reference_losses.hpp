#pragma once
// Double-precision CPU references for the ops in softmax, loss, argmax, grid_sample,
// image_filters, reduce, confusion and optim: written from the PyTorch / OpenCV definitions,
// loop by loop, so the GPU kernels are checked against an independent formulation.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace heatnet::test::ref {

using Vec = std::vector<double>;

// Pixel p of an (N, C, inner) tensor, channel c.
inline size_t at(size_t pix, size_t c, size_t C, size_t inner) { return (pix / inner) * C * inner + c * inner + pix % inner; }

inline Vec softmax(const Vec& x, size_t N, size_t C, size_t inner, bool log) {
  Vec y(x.size());
  for (size_t pix = 0; pix < N * inner; ++pix) {
    double m = -INFINITY, s = 0;
    for (size_t c = 0; c < C; ++c) m = std::max(m, x[at(pix, c, C, inner)]);
    for (size_t c = 0; c < C; ++c) s += std::exp(x[at(pix, c, C, inner)] - m);
    for (size_t c = 0; c < C; ++c) {
      double v = x[at(pix, c, C, inner)] - m;
      y[at(pix, c, C, inner)] = log ? v - std::log(s) : std::exp(v) / s;
    }
  }
  return y;
}

// Vector-Jacobian product of (log-)softmax computed from its definition (not the shortcut the
// kernels use): J_ij = y_i (delta_ij - y_j), or delta_ij - softmax_j for log-softmax.
inline Vec softmax_backward(const Vec& g, const Vec& x, size_t N, size_t C, size_t inner, bool log) {
  Vec p = softmax(x, N, C, inner, false), gx(x.size(), 0.0);
  for (size_t pix = 0; pix < N * inner; ++pix)
    for (size_t j = 0; j < C; ++j) {
      double acc = 0;
      for (size_t i = 0; i < C; ++i) {
        double pi = p[at(pix, i, C, inner)], pj = p[at(pix, j, C, inner)];
        double jac = log ? (i == j) - pj : pi * ((i == j) - pj);
        acc += g[at(pix, i, C, inner)] * jac;
      }
      gx[at(pix, j, C, inner)] = acc;
    }
  return gx;
}

// Hard-label CE with mode 0 Weights, 1 Counted, 2 All (see CeNormalize).
inline double cross_entropy(const Vec& x, const std::vector<int32_t>& labels, const Vec& w, size_t N, size_t C,
                            size_t inner, int32_t ignore, int mode) {
  Vec ls = softmax(x, N, C, inner, true);
  double num = 0, den = 0;
  for (size_t pix = 0; pix < N * inner; ++pix) {
    int32_t l = labels[pix];
    bool counted = l != ignore && l >= 0 && l < int32_t(C);
    double wi = w.empty() ? 1.0 : w[pix];
    if (counted) num -= wi * ls[at(pix, size_t(l), C, inner)];
    den += mode == 2 ? 1.0 : counted ? (mode == 0 ? wi : 1.0) : 0.0;
  }
  return num / den;
}

inline double cross_entropy_soft(const Vec& x, const Vec& t, size_t N, size_t C, size_t inner) {
  Vec ls = softmax(x, N, C, inner, true);
  double num = 0;
  for (size_t i = 0; i < x.size(); ++i) num -= t[i] * ls[i];
  return num / double(N * inner);
}

// Gradients of both CE forms: g (softmax * sum t - t) * w / den per counted pixel.
inline Vec cross_entropy_backward(const Vec& x, const std::vector<int32_t>& labels, const Vec& w, size_t N, size_t C,
                                  size_t inner, int32_t ignore, int mode, double g) {
  Vec p = softmax(x, N, C, inner, false), gx(x.size(), 0.0);
  double den = 0;
  for (size_t pix = 0; pix < N * inner; ++pix) {
    int32_t l = labels[pix];
    bool counted = l != ignore && l >= 0 && l < int32_t(C);
    double wi = w.empty() ? 1.0 : w[pix];
    den += mode == 2 ? 1.0 : counted ? (mode == 0 ? wi : 1.0) : 0.0;
  }
  for (size_t pix = 0; pix < N * inner; ++pix) {
    int32_t l = labels[pix];
    if (l == ignore || l < 0 || l >= int32_t(C)) continue;
    double wi = w.empty() ? 1.0 : w[pix];
    for (size_t c = 0; c < C; ++c) gx[at(pix, c, C, inner)] = g * wi / den * (p[at(pix, c, C, inner)] - (int32_t(c) == l));
  }
  return gx;
}

inline Vec cross_entropy_soft_backward(const Vec& x, const Vec& t, size_t N, size_t C, size_t inner, double g) {
  Vec p = softmax(x, N, C, inner, false), gx(x.size());
  for (size_t pix = 0; pix < N * inner; ++pix) {
    double ts = 0;
    for (size_t c = 0; c < C; ++c) ts += t[at(pix, c, C, inner)];
    for (size_t c = 0; c < C; ++c) {
      size_t i = at(pix, c, C, inner);
      gx[i] = g / double(N * inner) * (p[i] * ts - t[i]);
    }
  }
  return gx;
}

// torch.grid_sampler_2d, bilinear, zeros padding. Corner k at (x0 + k % 2, y0 + k / 2).
struct GridShape {
  size_t N, C, H, W, Ho, Wo;
  bool align;
};
inline double unnormalize(double g, size_t size, bool align) {
  return align ? (g + 1) / 2 * double(size - 1) : ((g + 1) * double(size) - 1) / 2;
}
inline Vec grid_sample(const Vec& in, const Vec& grid, const GridShape& s) {
  Vec out(s.N * s.C * s.Ho * s.Wo, 0.0);
  for (size_t n = 0; n < s.N; ++n)
    for (size_t p = 0; p < s.Ho * s.Wo; ++p) {
      double ix = unnormalize(grid[(n * s.Ho * s.Wo + p) * 2], s.W, s.align);
      double iy = unnormalize(grid[(n * s.Ho * s.Wo + p) * 2 + 1], s.H, s.align);
      double x0 = std::floor(ix), y0 = std::floor(iy);
      for (int k = 0; k < 4; ++k) {
        double cx = x0 + (k & 1), cy = y0 + (k >> 1);
        if (cx < 0 || cy < 0 || cx >= double(s.W) || cy >= double(s.H)) continue;
        double w = (1 - std::abs(ix - cx)) * (1 - std::abs(iy - cy));
        for (size_t c = 0; c < s.C; ++c)
          out[(n * s.C + c) * s.Ho * s.Wo + p] += w * in[((n * s.C + c) * s.H + size_t(cy)) * s.W + size_t(cx)];
      }
    }
  return out;
}
// Both gradients: the input's by scattering, the grid's by differentiating the weights.
inline void grid_sample_backward(const Vec& g, const Vec& in, const Vec& grid, const GridShape& s, Vec& gin, Vec& ggrid) {
  gin.assign(in.size(), 0.0);
  ggrid.assign(grid.size(), 0.0);
  double mx = s.align ? double(s.W - 1) / 2 : double(s.W) / 2, my = s.align ? double(s.H - 1) / 2 : double(s.H) / 2;
  for (size_t n = 0; n < s.N; ++n)
    for (size_t p = 0; p < s.Ho * s.Wo; ++p) {
      size_t gi = (n * s.Ho * s.Wo + p) * 2;
      double ix = unnormalize(grid[gi], s.W, s.align), iy = unnormalize(grid[gi + 1], s.H, s.align);
      double x0 = std::floor(ix), y0 = std::floor(iy);
      for (int k = 0; k < 4; ++k) {
        double cx = x0 + (k & 1), cy = y0 + (k >> 1);
        if (cx < 0 || cy < 0 || cx >= double(s.W) || cy >= double(s.H)) continue;
        double wx = 1 - std::abs(ix - cx), wy = 1 - std::abs(iy - cy);
        double sx = (k & 1) ? 1 : -1, sy = (k >> 1) ? 1 : -1;  // d wx / d ix, d wy / d iy
        for (size_t c = 0; c < s.C; ++c) {
          double go = g[(n * s.C + c) * s.Ho * s.Wo + p];
          size_t ii = ((n * s.C + c) * s.H + size_t(cy)) * s.W + size_t(cx);
          gin[ii] += wx * wy * go;
          ggrid[gi] += sx * wy * in[ii] * go * mx;
          ggrid[gi + 1] += wx * sy * in[ii] * go * my;
        }
      }
    }
}

// cv::borderInterpolate; -1 for a zero border outside. border: 0 zero, 1 replicate, 2 reflect-101.
inline long border_index(long j, long L, int border) {
  if (j >= 0 && j < L) return j;
  if (border == 0) return -1;
  if (border == 1) return j < 0 ? 0 : L - 1;
  if (L == 1) return 0;
  while (j < 0 || j >= L) j = j < 0 ? -j : 2 * L - 2 - j;
  return j;
}
// 1-D correlation of every line of (P, H, W) along x (axis 0) or y (axis 1); the adjoint scatters.
inline Vec filter1d(const Vec& x, const Vec& k, size_t P, size_t H, size_t W, int axis, int border, bool adjoint) {
  Vec out(x.size(), 0.0);
  long r = long(k.size() / 2);
  for (size_t pl = 0; pl < P; ++pl)
    for (size_t y = 0; y < H; ++y)
      for (size_t xx = 0; xx < W; ++xx) {
        long pos = axis ? long(y) : long(xx), L = axis ? long(H) : long(W);
        size_t o = (pl * H + y) * W + xx;
        for (long t = -r; t <= r; ++t) {
          long j = border_index(pos + t, L, border);
          if (j < 0) continue;
          size_t src = axis ? (pl * H + size_t(j)) * W + xx : (pl * H + y) * W + size_t(j);
          if (adjoint) out[src] += k[size_t(t + r)] * x[o];
          else out[o] += k[size_t(t + r)] * x[src];
        }
      }
  return out;
}

}  // namespace heatnet::test::ref
