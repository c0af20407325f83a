#pragma once
// Double-precision CPU references for the NN ops (tests/ops), written from PyTorch's CPU
// definitions. Layout: NCHW flattened; `planes` = N * C. Backward references are adjoints
// (scatters), independent of the GPU gathers, and are themselves checked by finite differences.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace heatnet::test::ref {

using Vec = std::vector<double>;

// ---- batch norm over [N, C, inner] ----
struct BnStats {
  Vec mean, var, invstd;  // var biased
};
inline BnStats bn_stats(const Vec& x, int n, int c, int inner, double eps) {
  BnStats s{Vec(c, 0.0), Vec(c, 0.0), Vec(c, 0.0)};
  const double m = double(n) * inner;
  for (int k = 0; k < c; ++k) {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < inner; ++j) s.mean[k] += x[(size_t(i) * c + k) * inner + j];
    s.mean[k] /= m;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < inner; ++j) {
        double d = x[(size_t(i) * c + k) * inner + j] - s.mean[k];
        s.var[k] += d * d;
      }
    s.var[k] /= m;
    s.invstd[k] = 1.0 / std::sqrt(s.var[k] + eps);
  }
  return s;
}
// y = (x - mean) * invstd * w + b, with given per-channel mean and invstd.
inline Vec bn_apply(const Vec& x, int n, int c, int inner, const Vec& mean, const Vec& invstd, const Vec& w,
                    const Vec& b) {
  Vec y(x.size());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < c; ++k)
      for (int j = 0; j < inner; ++j) {
        size_t e = (size_t(i) * c + k) * inner + j;
        y[e] = (x[e] - mean[k]) * invstd[k] * w[k] + b[k];
      }
  return y;
}
inline Vec bn_train(const Vec& x, int n, int c, int inner, const Vec& w, const Vec& b, double eps) {
  BnStats s = bn_stats(x, n, c, inner, eps);
  return bn_apply(x, n, c, inner, s.mean, s.invstd, w, b);
}
struct BnGrads {
  Vec dx, dw, db;
};
inline BnGrads bn_backward(const Vec& dy, const Vec& x, int n, int c, int inner, const Vec& w, double eps) {
  BnStats s = bn_stats(x, n, c, inner, eps);
  BnGrads g{Vec(x.size()), Vec(c, 0.0), Vec(c, 0.0)};
  const double m = double(n) * inner;
  for (int k = 0; k < c; ++k) {
    double sdy = 0, sdot = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < inner; ++j) {
        size_t e = (size_t(i) * c + k) * inner + j;
        sdy += dy[e];
        sdot += dy[e] * (x[e] - s.mean[k]);
      }
    g.db[k] = sdy;
    g.dw[k] = sdot * s.invstd[k];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < inner; ++j) {
        size_t e = (size_t(i) * c + k) * inner + j;
        double xhat = (x[e] - s.mean[k]) * s.invstd[k];
        g.dx[e] = w[k] * s.invstd[k] * (dy[e] - sdy / m - xhat * s.invstd[k] * sdot / m);
      }
  }
  return g;
}

// ---- activations ----
inline Vec leaky(const Vec& x, double slope) {
  Vec y(x.size());
  for (size_t i = 0; i < x.size(); ++i) y[i] = x[i] > 0 ? x[i] : x[i] * slope;
  return y;
}
inline Vec leaky_backward(const Vec& dy, const Vec& x, double slope) {
  Vec g(x.size());
  for (size_t i = 0; i < x.size(); ++i) g[i] = x[i] > 0 ? dy[i] : dy[i] * slope;
  return g;
}
// PReLU with w of size 1 (shared) or c (per channel).
inline Vec prelu(const Vec& x, int c, int inner, const Vec& w) {
  Vec y(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    double a = w.size() == 1 ? w[0] : w[(i / inner) % c];
    y[i] = x[i] > 0 ? x[i] : a * x[i];
  }
  return y;
}
inline Vec prelu_backward_input(const Vec& dy, const Vec& x, int c, int inner, const Vec& w) {
  Vec g(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    double a = w.size() == 1 ? w[0] : w[(i / inner) % c];
    g[i] = x[i] > 0 ? dy[i] : a * dy[i];
  }
  return g;
}
inline Vec prelu_backward_weight(const Vec& dy, const Vec& x, int c, int inner, size_t wsize) {
  Vec g(wsize, 0.0);
  for (size_t i = 0; i < x.size(); ++i)
    if (!(x[i] > 0)) g[wsize == 1 ? 0 : (i / inner) % c] += x[i] * dy[i];
  return g;
}

// ---- max pooling ----
struct PoolGeom {
  int H, W, kh, kw, sh, sw, ph, pw, dh, dw;
  int OH() const { return (H + 2 * ph - dh * (kh - 1) - 1) / sh + 1; }
  int OW() const { return (W + 2 * pw - dw * (kw - 1) - 1) / sw + 1; }
};
struct MaxPoolOut {
  Vec y;
  std::vector<int32_t> idx;
};
inline MaxPoolOut maxpool(const Vec& x, int planes, const PoolGeom& g) {
  const int OH = g.OH(), OW = g.OW();
  MaxPoolOut o{Vec(size_t(planes) * OH * OW), std::vector<int32_t>(size_t(planes) * OH * OW)};
  for (int p = 0; p < planes; ++p)
    for (int oh = 0; oh < OH; ++oh)
      for (int ow = 0; ow < OW; ++ow) {
        double best = -std::numeric_limits<double>::infinity();
        int bi = -1;
        for (int a = 0; a < g.kh; ++a)
          for (int b = 0; b < g.kw; ++b) {
            int ih = oh * g.sh - g.ph + a * g.dh, iw = ow * g.sw - g.pw + b * g.dw;
            if (ih < 0 || ih >= g.H || iw < 0 || iw >= g.W) continue;
            double v = x[(size_t(p) * g.H + ih) * g.W + iw];
            if (bi < 0 || v > best) best = v, bi = ih * g.W + iw;
          }
        size_t e = (size_t(p) * OH + oh) * OW + ow;
        o.y[e] = best;
        o.idx[e] = bi;
      }
  return o;
}
inline Vec maxpool_backward(const Vec& dy, const std::vector<int32_t>& idx, int planes, const PoolGeom& g) {
  const size_t out_plane = size_t(g.OH()) * g.OW();
  Vec dx(size_t(planes) * g.H * g.W, 0.0);
  for (int p = 0; p < planes; ++p)
    for (size_t o = 0; o < out_plane; ++o) dx[size_t(p) * g.H * g.W + idx[p * out_plane + o]] += dy[p * out_plane + o];
  return dx;
}

// ---- adaptive average pooling ----
inline int bin_start(int i, int in, int out) { return int(std::floor(double(i) * in / out)); }
inline int bin_end(int i, int in, int out) { return int(std::ceil(double(i + 1) * in / out)); }
inline Vec adaptive_avg(const Vec& x, int planes, int H, int W, int OH, int OW) {
  Vec y(size_t(planes) * OH * OW);
  for (int p = 0; p < planes; ++p)
    for (int oh = 0; oh < OH; ++oh)
      for (int ow = 0; ow < OW; ++ow) {
        int h0 = bin_start(oh, H, OH), h1 = bin_end(oh, H, OH), w0 = bin_start(ow, W, OW), w1 = bin_end(ow, W, OW);
        double s = 0;
        for (int h = h0; h < h1; ++h)
          for (int w = w0; w < w1; ++w) s += x[(size_t(p) * H + h) * W + w];
        y[(size_t(p) * OH + oh) * OW + ow] = s / ((h1 - h0) * (w1 - w0));
      }
  return y;
}
inline Vec adaptive_avg_backward(const Vec& dy, int planes, int H, int W, int OH, int OW) {
  Vec dx(size_t(planes) * H * W, 0.0);
  for (int p = 0; p < planes; ++p)
    for (int oh = 0; oh < OH; ++oh)
      for (int ow = 0; ow < OW; ++ow) {
        int h0 = bin_start(oh, H, OH), h1 = bin_end(oh, H, OH), w0 = bin_start(ow, W, OW), w1 = bin_end(ow, W, OW);
        double g = dy[(size_t(p) * OH + oh) * OW + ow] / ((h1 - h0) * (w1 - w0));
        for (int h = h0; h < h1; ++h)
          for (int w = w0; w < w1; ++w) dx[(size_t(p) * H + h) * W + w] += g;
      }
  return dx;
}

// ---- bilinear resize (upsample_bilinear2d) ----
// scale: the user's scale factor or 0 (sizes decide), as in PyTorch's area_pixel_compute_scale.
inline double bilinear_scale(int in, int out, bool align, double scale) {
  if (align) return out > 1 ? double(in - 1) / (out - 1) : 0.0;
  return scale > 0 ? 1.0 / scale : double(in) / out;
}
struct Taps {
  int i0, i1;
  double l0, l1;
};
inline Taps bilinear_taps(double r, int o, int in, bool align) {
  double src = align ? r * o : std::max(r * (o + 0.5) - 0.5, 0.0);
  int f = std::clamp(int(std::floor(src)), 0, in - 1);
  double l1 = std::clamp(src - f, 0.0, 1.0);
  return {f, f + (f < in - 1 ? 1 : 0), 1.0 - l1, l1};
}
inline Vec bilinear(const Vec& x, int planes, int H, int W, int OH, int OW, bool align, double sh = 0, double sw = 0) {
  const double rh = bilinear_scale(H, OH, align, sh), rw = bilinear_scale(W, OW, align, sw);
  Vec y(size_t(planes) * OH * OW);
  for (int p = 0; p < planes; ++p)
    for (int oh = 0; oh < OH; ++oh) {
      Taps th = bilinear_taps(rh, oh, H, align);
      for (int ow = 0; ow < OW; ++ow) {
        Taps tw = bilinear_taps(rw, ow, W, align);
        auto at = [&](int h, int w) { return x[(size_t(p) * H + h) * W + w]; };
        y[(size_t(p) * OH + oh) * OW + ow] = th.l0 * (tw.l0 * at(th.i0, tw.i0) + tw.l1 * at(th.i0, tw.i1)) +
                                             th.l1 * (tw.l0 * at(th.i1, tw.i0) + tw.l1 * at(th.i1, tw.i1));
      }
    }
  return y;
}
inline Vec bilinear_backward(const Vec& dy, int planes, int H, int W, int OH, int OW, bool align, double sh = 0,
                             double sw = 0) {
  const double rh = bilinear_scale(H, OH, align, sh), rw = bilinear_scale(W, OW, align, sw);
  Vec dx(size_t(planes) * H * W, 0.0);
  for (int p = 0; p < planes; ++p)
    for (int oh = 0; oh < OH; ++oh) {
      Taps th = bilinear_taps(rh, oh, H, align);
      for (int ow = 0; ow < OW; ++ow) {
        Taps tw = bilinear_taps(rw, ow, W, align);
        double g = dy[(size_t(p) * OH + oh) * OW + ow];
        auto add = [&](int h, int w, double v) { dx[(size_t(p) * H + h) * W + w] += v; };
        add(th.i0, tw.i0, th.l0 * tw.l0 * g);
        add(th.i0, tw.i1, th.l0 * tw.l1 * g);
        add(th.i1, tw.i0, th.l1 * tw.l0 * g);
        add(th.i1, tw.i1, th.l1 * tw.l1 * g);
      }
    }
  return dx;
}

}  // namespace heatnet::test::ref
