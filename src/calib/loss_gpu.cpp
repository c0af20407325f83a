// The calibration loss on the GPU (formulas in calib/loss.hpp): project + sample, edge
// difference, the 51-tap Gaussian (calib/blur_x, blur_y; zero border, its own adjoint), then
// the per-pixel parameter gradient folded per workgroup and summed by ops::sum_batch.
// The batch is split into chunks of images whose four sample planes fit one binding (a
// 1920x650 image's are 20 MB; lavapipe allows 128 MiB); each chunk is one set of dispatches.
#include <algorithm>
#include <cstring>

#include "heatnet/calib/loss.hpp"
#include "ops/texel_input.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include <cmath>

#include "heatnet/ops/elementwise.hpp"
#include "heatnet/ops/image_filters.hpp"
#include "heatnet/ops/reduce.hpp"
#include "heatnet/tensor/tensor.hpp"

namespace heatnet::calib {
namespace {

struct ProjectPush {
  uint32_t W, H, Wt, Ht, count;
};
struct EdgePush {
  uint32_t W, H, count;
};
struct CombinePush {
  uint32_t plane, count;
};
struct GradPush {
  uint32_t W, H, count;
  float scale;
};
struct BlurPush {
  uint32_t W, H, planes;
  int32_t radius;
  uint32_t segments;
};
constexpr int kBlurOut = 8;       // outputs per invocation of calib/blur_x, blur_y (OUT)
constexpr int kBlurTapFloats = 256;  // the Taps block (vec4 w4[64])
constexpr int kParamFloats = 96;
constexpr uint32_t kGradItems = 32;  // pixels per invocation of calib/param_grad (ITEMS)

// The block calib_model.glsl reads.
std::vector<float> param_block(const ThermalParams& p, const Pinhole& K) {
  std::vector<float> b(kParamFloats, 0.0f);
  const Pose T = exp_se3(p.xi, p.form);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) b[size_t(r * 3 + c)] = float(T.R[c][r]);  // glm is column-major
    b[size_t(9 + r)] = float(T.t[r]);
  }
  const double v[8] = {p.fx, p.fy, p.cx, p.cy, p.dist[0], p.dist[1], p.dist[2], p.dist[3]};
  for (int i = 0; i < 8; ++i) b[size_t(12 + i)] = float(v[i]);
  b[20] = float(K.fx);
  b[21] = float(K.fy);
  b[22] = float(K.cx);
  b[23] = float(K.cy);
  Mat36 A0, Aj;
  transform(p.xi, glm::dvec3(0.0), &A0, p.form);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 6; ++k) b[size_t(24 + r * 6 + k)] = float(A0[r][k]);
  for (int j = 0; j < 3; ++j) {
    glm::dvec3 e(0.0);
    e[j] = 1.0;
    transform(p.xi, e, &Aj, p.form);
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 6; ++k) b[size_t(42 + 18 * j + r * 6 + k)] = float(Aj[r][k] - A0[r][k]);
  }
  return b;
}

}  // namespace

struct GpuLoss::Impl {
  gpu::Device& dev;
  int W, H, Wt, Ht, max_batch;
  LossConfig cfg;
  int per_chunk = 1;  // images per chunk
  struct Chunk {
    int images = 0;
    Tensor depth, redge, thermal, sampled, e, c, tmp, blurred, grad_e, partial;
    Tensor u, mixed, coef;                // matched scale: G*A, the mix fed to the backward blur
    bool u_stale = true;                  // whether u is behind the uploaded images
    std::vector<double> uu, su;           // per image: |G*A|^2 and sum of G*A
    uint32_t groups = 0;
    std::vector<const LossPair*> held;  // the pair in each slot (nullptr: none)
    bool cleared = false;               // whether the unused slots' depth has been zeroed
  };
  std::vector<Chunk> chunks;
  int batch = 0;
  Tensor params, taps;
  int radius = 0;
  // The fast kernels (texel-buffer reads, the row layout of calib_rows.glsl) on CPU devices
  // where every plane can be viewed as texels and the rows fit a dispatch; the flat
  // storage-buffer kernels stay the oracle and the GPU path (HEATNET_CALIB_LEGACY=1 forces
  // them; read per loss, so tests can compare).
  bool fast = false;
  // The blur through ops::filter1d's vec4 passes where the rows are whole vec4s (fast CPU path;
  // HEATNET_CALIB_BLUR_LEGACY=1, read when the loss is made, keeps blur.comp).
  bool ops_blur = false;
  std::vector<float> tap_list;
  gpu::Groups row_groups(uint32_t local, uint32_t rows_per_group, int images) const {
    return {uint32_t((W + local - 1) / local), uint32_t((uint32_t(images) * H + rows_per_group - 1) / rows_per_group), 1};
  }

  void run_blur(Chunk& ch, const Tensor& in, const Tensor& out) {
    gpu::Stream& st = dev.stream();
    if (ops_blur) {
      // ops' vec4 passes (filter_x_quads / filter_y_quads): the same products added in the same
      // order as blur.comp (zeros, then the taps from the first), so the same bits, at about a
      // third of the r25 kernel's time (a vec4 texel a load against one float: session 14).
      const Tensor planes = in.reshape({ch.images, 1, H, W});
      const Tensor bx = ops::filter1d(planes, tap_list, ops::Axis::X, ops::Border::Zero);
      const Tensor by = ops::filter1d(bx, tap_list, ops::Axis::Y, ops::Border::Zero);
      st.copy(by.span(), out.span());
      return;
    }
    // The paper's 51 taps have their own unrolled kernels (blur.comp, RADIUS).
    const char* variant = !fast ? "" : radius == 25 ? "_r25" : "_texel";
    gpu::Kernel& kx = dev.kernels().get(std::string("calib/blur_x") + variant);
    gpu::Kernel& ky = dev.kernels().get(std::string("calib/blur_y") + variant);
    const auto src = [&](const Tensor& t) { return fast ? gpu::texel(t.span(), VK_FORMAT_R32_SFLOAT) : gpu::Arg(t.span()); };
    const uint32_t sx = uint32_t((W + kBlurOut - 1) / kBlurOut), sy = uint32_t((H + kBlurOut - 1) / kBlurOut);
    const uint32_t planes = uint32_t(ch.images);
    st.dispatch(kx, {src(in), ch.tmp.span(), taps.span()}, BlurPush{uint32_t(W), uint32_t(H), planes, radius, sx},
                st.groups_for(kx, uint64_t(planes) * uint32_t(H) * sx));
    st.dispatch(ky, {src(ch.tmp), out.span(), taps.span()}, BlurPush{uint32_t(W), uint32_t(H), planes, radius, sy},
                st.groups_for(ky, uint64_t(planes) * sy * uint32_t(W)));
  }
};

GpuLoss::GpuLoss(gpu::Device& dev, int W, int H, int Wt, int Ht, int max_batch, LossConfig cfg)
    : impl_(new Impl{dev, W, H, Wt, Ht, max_batch, cfg}) {
  if (W < 3 || H < 3 || Wt < 2 || Ht < 2 || max_batch < 1) throw Error("GpuLoss: bad sizes");
  if (cfg.blur_taps < 1 || cfg.blur_taps % 2 == 0 || !(cfg.blur_sigma > 0))
    throw Error("GpuLoss: the blur needs an odd number of taps and sigma > 0");
  const int64_t n = int64_t(W) * H;
  const uint64_t limit = dev.profile().max_storage_range;
  impl_->per_chunk = int(std::clamp<uint64_t>(limit / (uint64_t(n) * 16), 1, uint64_t(max_batch)));
  if (uint64_t(n) * 16 > limit) throw Error("GpuLoss: one image's sample planes exceed one storage binding");
  if (cfg.blur_taps + 2 * (kBlurOut - 1) > kBlurTapFloats) throw Error("GpuLoss: at most 242 blur taps");
  const std::vector<double> k = ops::gaussian_kernel(cfg.blur_taps, cfg.blur_sigma);
  impl_->radius = cfg.blur_taps / 2;
  std::vector<float> wpad(kBlurTapFloats, 0.0f);  // zero-padded by OUT - 1 each side (blur.comp)
  for (size_t t = 0; t < k.size(); ++t) wpad[t + kBlurOut - 1] = float(k[t]);
  impl_->tap_list.assign(k.begin(), k.end());
  impl_->taps = Tensor(dev, {kBlurTapFloats});
  impl_->taps.upload(wpad.data());
  for (int done = 0; done < max_batch; done += impl_->per_chunk) {
    Impl::Chunk ch;
    ch.images = std::min(impl_->per_chunk, max_batch - done);
    const int64_t m = n * ch.images;
    ch.depth = Tensor(dev, {m});
    ch.redge = Tensor(dev, {m});
    ch.thermal = Tensor(dev, {int64_t(Wt) * Ht * ch.images});
    ch.sampled = Tensor(dev, {4 * m});
    ch.e = Tensor(dev, {m});
    ch.c = Tensor(dev, {2 * m});
    ch.tmp = Tensor(dev, {m});
    ch.blurred = Tensor(dev, {m});
    ch.grad_e = Tensor(dev, {m});
    if (cfg.edge_scale != EdgeScale::Fixed) {
      ch.u = Tensor(dev, {m});
      ch.mixed = Tensor(dev, {m});
      ch.coef = Tensor(dev, {3 * int64_t(ch.images)});
    }
    impl_->chunks.push_back(std::move(ch));
  }
  // The fast kernels read every input plane as texels (on CPU devices, as ops' texel inputs)
  // and need a workgroup row per image row.
  impl_->fast = !ops::detail::env_switch("HEATNET_CALIB_LEGACY") &&
                uint64_t(impl_->per_chunk) * uint64_t(H) <= dev.profile().max_workgroup_count[1];
  for (const Impl::Chunk& ch : impl_->chunks)
    for (const Tensor* t : {&ch.depth, &ch.redge, &ch.thermal, &ch.sampled, &ch.e, &ch.c, &ch.tmp, &ch.blurred, &ch.grad_e,
                            &ch.mixed})
      if (t->defined() && !ops::detail::texel_view_ok(t->span(), 4)) impl_->fast = false;
  impl_->ops_blur = impl_->fast && W % 4 == 0 && !ops::detail::env_switch("HEATNET_CALIB_BLUR_LEGACY");
  gpu::Kernel& kg = dev.kernels().get(impl_->fast ? "calib/param_grad_rows" : "calib/param_grad");
  for (Impl::Chunk& ch : impl_->chunks) {
    const uint64_t m = uint64_t(n) * uint64_t(ch.images);
    const gpu::Groups g = impl_->fast ? impl_->row_groups(kg.local_size()[0], kGradItems, ch.images)
                                      : dev.stream().groups_for(kg, (m + kGradItems - 1) / kGradItems);
    ch.groups = g.x * g.y * g.z;
    ch.partial = Tensor(dev, {int64_t(ch.groups), kNumParams});
  }
  impl_->params = Tensor(dev, {kParamFloats});
}

GpuLoss::~GpuLoss() = default;

bool GpuLoss::fast_kernels() const { return impl_->fast; }
bool GpuLoss::ops_blur() const { return impl_->ops_blur; }

void GpuLoss::forget_uploads() {
  for (Impl::Chunk& ch : impl_->chunks) {
    std::fill(ch.held.begin(), ch.held.end(), nullptr);
    ch.cleared = false;  // a slot left unused next time must be zeroed again
  }
}

void GpuLoss::set_batch(const std::vector<const LossPair*>& pairs) {
  Impl& m = *impl_;
  if (pairs.empty() || int(pairs.size()) > m.max_batch)
    throw Error("GpuLoss: batch of " + std::to_string(pairs.size()) + " (1 to " + std::to_string(m.max_batch) + ")");
  const uint64_t n = uint64_t(m.W) * m.H * 4, nt = uint64_t(m.Wt) * m.Ht * 4;  // bytes per plane
  gpu::Stream& st = m.dev.stream();
  // Each image goes straight from its LossPair into its slot (no staging vectors); a slot that
  // still holds the same pair is not copied again.
  size_t next = 0;
  for (Impl::Chunk& ch : m.chunks) {
    ch.held.resize(size_t(ch.images), nullptr);
    for (int b = 0; b < ch.images; ++b) {
      const LossPair* p = next < pairs.size() ? pairs[next++] : nullptr;
      if (p && (p->width != m.W || p->height != m.H || p->thermal_width != m.Wt || p->thermal_height != m.Ht))
        throw Error("GpuLoss: pair of another size");
      if (p && p == ch.held[size_t(b)]) continue;
      const uint64_t o = uint64_t(b) * n;
      if (p) {
        st.upload(ch.depth.span().sub(o, n), p->depth.data());
        st.upload(ch.redge.span().sub(o, n), p->rgb_edge.data());
        st.upload(ch.thermal.span().sub(uint64_t(b) * nt, nt), p->thermal.data());
      } else if (ch.held[size_t(b)] || !ch.cleared) {
        st.fill(ch.depth.span().sub(o, n), 0u);  // an unused slot: depth 0, no pixel contributes
      }
      ch.held[size_t(b)] = p;
      ch.u_stale = true;
    }
    ch.cleared = true;
  }
  m.batch = int(pairs.size());
}

namespace {

// Per-image sums over the planes of a chunk tensor {images * W * H}: shape {images}, on the device.
Tensor plane_sums(const Tensor& t, int images, int W, int H) { return ops::sum_per_channel(t.reshape({1, images, H, W})); }

std::vector<double> to_doubles(const Tensor& t) {
  const std::vector<float> v = t.to_vector<float>();
  return std::vector<double>(v.begin(), v.end());
}

}  // namespace

double GpuLoss::evaluate(const ThermalParams& params, ParamVec* grad) {
  Impl& m = *impl_;
  if (m.batch == 0) throw Error("GpuLoss: evaluate before set_batch");
  const std::vector<float> block = param_block(params, m.cfg.K_rgb);
  m.params.upload(block.data());
  gpu::Stream& st = m.dev.stream();
  const char* variant = m.fast ? "_rows" : "";
  gpu::Kernel& kp = m.dev.kernels().get(std::string("calib/project") + variant);
  gpu::Kernel& ke = m.dev.kernels().get(std::string("calib/edge_diff") + variant);
  gpu::Kernel& kg = m.dev.kernels().get(std::string("calib/param_grad") + variant);
  const auto in = [&](const Tensor& t) { return m.fast ? gpu::texel(t.span(), VK_FORMAT_R32_SFLOAT) : gpu::Arg(t.span()); };
  const auto groups = [&](gpu::Kernel& k, uint32_t count, uint32_t rows_per_group, int images, uint32_t items) {
    return m.fast ? m.row_groups(k.local_size()[0], rows_per_group, images) : st.groups_for(k, (count + items - 1) / items);
  };
  const double N = double(m.batch) * m.W * m.H;
  const bool fixed = m.cfg.edge_scale == EdgeScale::Fixed;
  const int n_plane = m.W * m.H;
  // Forward: blurred = G*E per chunk; for the matched scales also the per-image sums.
  // Recorded per chunk, read back after the loop (one wait): for the fixed scale the sum of
  // squares; for the others |G*A|^2 and sum G*A (when the images changed), <G*A, B>, |B|^2, sum B.
  std::vector<Tensor> losses;
  struct Sums {
    Tensor uu, su, ub, bb, sb;
  };
  std::vector<Sums> sums;
  int done = 0, active = 0;
  for (Impl::Chunk& ch : m.chunks) {
    if (done >= m.batch) break;
    done += ch.images;
    ++active;
    const uint32_t n = uint32_t(ch.images) * uint32_t(n_plane);
    st.dispatch(kp, {in(ch.depth), in(ch.thermal), m.params.span(), ch.sampled.span()},
                ProjectPush{uint32_t(m.W), uint32_t(m.H), uint32_t(m.Wt), uint32_t(m.Ht), n}, groups(kp, n, 1, ch.images, 1));
    st.dispatch(ke, {in(ch.sampled), in(ch.redge), ch.e.span(), ch.c.span()}, EdgePush{uint32_t(m.W), uint32_t(m.H), n},
                groups(ke, n, 1, ch.images, 1));
    m.run_blur(ch, ch.e, ch.blurred);
    if (fixed) {
      losses.push_back(ops::sum_squares(ch.blurred));
      continue;
    }
    Sums s;
    if (ch.u_stale) {  // rgb_edge is A (0 without depth): u = G*A, constant while the images stay
      m.run_blur(ch, ch.redge, ch.u);
      s.uu = plane_sums(ops::mul(ch.u, ch.u), ch.images, m.W, m.H);
      s.su = plane_sums(ch.u, ch.images, m.W, m.H);
    }
    s.ub = plane_sums(ops::mul(ch.u, ch.blurred), ch.images, m.W, m.H);
    s.bb = plane_sums(ops::mul(ch.blurred, ch.blurred), ch.images, m.W, m.H);
    s.sb = plane_sums(ch.blurred, ch.images, m.W, m.H);
    sums.push_back(std::move(s));
  }
  double L = 0;
  if (fixed) {
    for (const Tensor& t : losses) L += double(t.to_vector<float>()[0]) / N;
  } else {
    // Per image, from sums over u = G*A and B = G*E = u - w (calib/loss.hpp, matched_scale).
    done = 0;
    for (int k = 0; k < active; ++k) {
      Impl::Chunk& ch = m.chunks[size_t(k)];
      if (ch.u_stale) {
        ch.uu = to_doubles(sums[size_t(k)].uu);
        ch.su = to_doubles(sums[size_t(k)].su);
        ch.u_stale = false;
      }
      const std::vector<double> ub = to_doubles(sums[size_t(k)].ub), bb = to_doubles(sums[size_t(k)].bb),
                                sb = to_doubles(sums[size_t(k)].sb);
      std::vector<float> coef(3 * size_t(ch.images), 0.0f);
      for (int b = 0; b < ch.images && done + b < m.batch; ++b) {
        const size_t B = size_t(b);
        double uu = ch.uu[B], uw = uu - ub[B], ww = uu - 2 * ub[B] + bb[B];
        double mu = 0, mw = 0;
        if (m.cfg.edge_scale == EdgeScale::Centred) {
          mu = ch.su[B] / n_plane;
          mw = (ch.su[B] - sb[B]) / n_plane;
          uu -= mu * mu * n_plane;
          uw -= mu * mw * n_plane;
          ww -= mw * mw * n_plane;
        }
        const MatchedScale ms = matched_scale(uu, uw, ww);
        L += ms.loss / N;
        coef[3 * B] = float(ms.alpha);
        coef[3 * B + 1] = float(ms.beta);
        coef[3 * B + 2] = float(-(ms.alpha * mu + ms.beta * (mu - mw)));
      }
      done += ch.images;
      ch.coef.upload(coef.data());
    }
  }
  if (!grad) return L;
  // Backward: dL/dE = G (2 / N) mix; the factor rides on the gradient kernel's scale.
  gpu::Kernel& kc = m.dev.kernels().get("calib/combine");
  std::vector<Tensor> grads;
  for (int k = 0; k < active; ++k) {
    Impl::Chunk& ch = m.chunks[size_t(k)];
    const uint32_t n = uint32_t(ch.images) * uint32_t(n_plane);
    if (fixed) {
      m.run_blur(ch, ch.blurred, ch.grad_e);
    } else {
      st.dispatch(kc, {ch.u.span(), ch.blurred.span(), ch.coef.span(), ch.mixed.span()}, CombinePush{uint32_t(n_plane), n},
                  st.groups_for(kc, n));
      m.run_blur(ch, ch.mixed, ch.grad_e);
    }
    st.dispatch(kg, {in(ch.depth), in(ch.sampled), in(ch.grad_e), in(ch.c), m.params.span(), ch.partial.span()},
                GradPush{uint32_t(m.W), uint32_t(m.H), n, float(2.0 / N)}, groups(kg, n, kGradItems, ch.images, kGradItems));
    grads.push_back(ops::sum_batch(ch.partial));
  }
  grad->fill(0.0);
  for (const Tensor& t : grads) {
    const std::vector<float> g = t.to_vector<float>();
    for (int k = 0; k < kNumParams; ++k) (*grad)[size_t(k)] += g[size_t(k)];
  }
  return L;
}

double loss_over_pairs(GpuLoss& loss, std::span<const LossPair> pairs, int max_batch, const ThermalParams& params,
                       ParamVec* grad) {
  if (pairs.empty() || max_batch < 1) throw Error("loss_over_pairs: no pairs or an empty batch");
  double total = 0;
  if (grad) grad->fill(0);
  for (size_t i = 0; i < pairs.size(); i += size_t(max_batch)) {
    std::vector<const LossPair*> b;
    for (size_t j = i; j < std::min(pairs.size(), i + size_t(max_batch)); ++j) b.push_back(&pairs[j]);
    loss.set_batch(b);
    ParamVec g;
    const double w = double(b.size()) / double(pairs.size());
    total += w * loss.evaluate(params, grad ? &g : nullptr);
    if (grad)
      for (int k = 0; k < kNumParams; ++k) (*grad)[size_t(k)] += w * g[size_t(k)];
  }
  return total;
}

}  // namespace heatnet::calib
