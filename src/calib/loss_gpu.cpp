// The calibration loss on the GPU (formulas in calib/loss.hpp): project + sample, edge
// difference, the 51-tap Gaussian (calib/blur_x, blur_y; zero border, its own adjoint), then
// the per-pixel parameter gradient folded per workgroup and summed by ops::sum_batch.
// The batch is split into chunks of images whose four sample planes fit one binding (a
// 1920x650 image's are 20 MB; lavapipe allows 128 MiB); each chunk is one set of dispatches.
#include <algorithm>
#include <cstring>

#include "heatnet/calib/loss.hpp"
#include "heatnet/error.hpp"
#include "heatnet/gpu/device.hpp"
#include "heatnet/gpu/kernel.hpp"
#include "heatnet/gpu/stream.hpp"
#include <cmath>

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
struct GradPush {
  uint32_t W, H, count;
  float scale;
};
struct BlurPush {
  uint32_t W, H, count;
  int32_t radius;
  float inv_two_sigma2, norm;
};
constexpr int kParamFloats = 96;
constexpr uint32_t kGradItems = 8;  // pixels per invocation of calib/param_grad (ITEMS)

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
    uint32_t groups = 0;
  };
  std::vector<Chunk> chunks;
  int batch = 0;
  Tensor params;
  BlurPush blur{};

  void run_blur(Chunk& ch, const Tensor& in, const Tensor& out) {
    gpu::Stream& st = dev.stream();
    gpu::Kernel& kx = dev.kernels().get("calib/blur_x");
    gpu::Kernel& ky = dev.kernels().get("calib/blur_y");
    BlurPush p = blur;
    p.count = uint32_t(ch.images) * uint32_t(W) * uint32_t(H);
    st.dispatch(kx, {in.span(), ch.tmp.span()}, p, st.groups_for(kx, p.count));
    st.dispatch(ky, {ch.tmp.span(), out.span()}, p, st.groups_for(ky, p.count));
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
  const std::vector<double> k = ops::gaussian_kernel(cfg.blur_taps, cfg.blur_sigma);
  const int r = cfg.blur_taps / 2;
  impl_->blur = {uint32_t(W), uint32_t(H), 0, r, float(0.5 / (cfg.blur_sigma * cfg.blur_sigma)),
                 float(k[size_t(r)])};  // the centre tap is the normalisation (exp(0) = 1)
  gpu::Kernel& kg = dev.kernels().get("calib/param_grad");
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
    const gpu::Groups g = dev.stream().groups_for(kg, (uint64_t(m) + kGradItems - 1) / kGradItems);
    ch.groups = g.x * g.y * g.z;
    ch.partial = Tensor(dev, {int64_t(ch.groups), kNumParams});
    impl_->chunks.push_back(std::move(ch));
  }
  impl_->params = Tensor(dev, {kParamFloats});
}

GpuLoss::~GpuLoss() = default;

void GpuLoss::set_batch(const std::vector<const LossPair*>& pairs) {
  Impl& m = *impl_;
  if (pairs.empty() || int(pairs.size()) > m.max_batch)
    throw Error("GpuLoss: batch of " + std::to_string(pairs.size()) + " (1 to " + std::to_string(m.max_batch) + ")");
  const size_t n = size_t(m.W) * m.H, nt = size_t(m.Wt) * m.Ht;
  std::vector<float> depth, redge, thermal;
  size_t next = 0;
  for (Impl::Chunk& ch : m.chunks) {
    depth.assign(n * ch.images, 0.0f);
    redge.assign(n * ch.images, 0.0f);
    thermal.assign(nt * ch.images, 0.0f);
    for (int b = 0; b < ch.images && next < pairs.size(); ++b, ++next) {
      const LossPair& p = *pairs[next];
      if (p.width != m.W || p.height != m.H || p.thermal_width != m.Wt || p.thermal_height != m.Ht)
        throw Error("GpuLoss: pair of another size");
      std::copy(p.depth.begin(), p.depth.end(), depth.begin() + ptrdiff_t(n * b));
      std::copy(p.rgb_edge.begin(), p.rgb_edge.end(), redge.begin() + ptrdiff_t(n * b));
      std::copy(p.thermal.begin(), p.thermal.end(), thermal.begin() + ptrdiff_t(nt * b));
    }
    // Unused image slots keep depth 0: no pixel of theirs contributes.
    ch.depth.upload(depth.data());
    ch.redge.upload(redge.data());
    ch.thermal.upload(thermal.data());
  }
  m.batch = int(pairs.size());
}

double GpuLoss::evaluate(const ThermalParams& params, ParamVec* grad) {
  Impl& m = *impl_;
  if (m.batch == 0) throw Error("GpuLoss: evaluate before set_batch");
  const std::vector<float> block = param_block(params, m.cfg.K_rgb);
  m.params.upload(block.data());
  gpu::Stream& st = m.dev.stream();
  gpu::Kernel& kp = m.dev.kernels().get("calib/project");
  gpu::Kernel& ke = m.dev.kernels().get("calib/edge_diff");
  gpu::Kernel& kg = m.dev.kernels().get("calib/param_grad");
  const double N = double(m.batch) * m.W * m.H;
  std::vector<Tensor> losses, grads;
  int done = 0;
  for (Impl::Chunk& ch : m.chunks) {
    if (done >= m.batch) break;
    done += ch.images;
    const uint32_t n = uint32_t(ch.images) * uint32_t(m.W) * uint32_t(m.H);
    st.dispatch(kp, {ch.depth.span(), ch.thermal.span(), m.params.span(), ch.sampled.span()},
                ProjectPush{uint32_t(m.W), uint32_t(m.H), uint32_t(m.Wt), uint32_t(m.Ht), n}, st.groups_for(kp, n));
    st.dispatch(ke, {ch.sampled.span(), ch.redge.span(), ch.e.span(), ch.c.span()},
                EdgePush{uint32_t(m.W), uint32_t(m.H), n}, st.groups_for(ke, n));
    m.run_blur(ch, ch.e, ch.blurred);
    losses.push_back(ops::sum_squares(ch.blurred));
    if (!grad) continue;
    // dL/dblurred = 2 blurred / N: the factor rides on the gradient kernel's scale.
    m.run_blur(ch, ch.blurred, ch.grad_e);
    st.dispatch(kg, {ch.depth.span(), ch.sampled.span(), ch.grad_e.span(), ch.c.span(), m.params.span(), ch.partial.span()},
                GradPush{uint32_t(m.W), uint32_t(m.H), n, float(2.0 / N)}, st.groups_for(kg, (n + kGradItems - 1) / kGradItems));
    grads.push_back(ops::sum_batch(ch.partial));
  }
  double L = 0;
  for (const Tensor& t : losses) L += double(t.to_vector<float>()[0]) / N;
  if (grad) {
    grad->fill(0.0);
    for (const Tensor& t : grads) {
      const std::vector<float> g = t.to_vector<float>();
      for (int k = 0; k < kNumParams; ++k) (*grad)[size_t(k)] += g[size_t(k)];
    }
  }
  return L;
}

}  // namespace heatnet::calib
