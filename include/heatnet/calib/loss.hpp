#pragma once
// The paper's target-less calibration loss (section IV-A) and its exact gradient with respect
// to the 14 thermal parameters (camera_model.hpp order), on the GPU and as a double CPU
// reference.
//
// For every left RGB pixel p with depth d > 0: X = d K_rgb^-1 [p, 1], thermal pixel
// q(p) = project(params, X); S(p) = bilinear sample of the normalised thermal image at q(p)
// (integer coordinates are pixel centres); M0(p) = 1 where d > 0, the point is in front and q
// lies inside [0, Wt-1] x [0, Ht-1].
// Edges: |g| = sqrt(gx^2 + gy^2 + 1e-6) of central differences (f(x+1) - f(x-1)) / 2 on the
// RGB grid. The sign of an edge differs between visible and thermal (a warm wall can be dark),
// so the loss compares gradient magnitudes: E(p) = |grad R|(p) - |grad S|(p) where p and its
// four neighbours have M0 = 1; E(p) = |grad R|(p) where p has depth but not all five are
// sampled (else pushing RGB pixels out of the thermal image would lower the loss: with a
// constant-N mean it did, and focal lengths grew 10-30% on the synthetic rig); E = 0 unless p
// and its four neighbours have depth (keep_edges_inside_depth), and on the image border.
// Normalisation (constants, independent of the parameters): R is grey in [0, 1] divided by
// the mean |grad R| over the pixels A keeps; the thermal image (raw counts less their mean)
// is multiplied by (f_rgb / f_thermal_initial) / mean |grad T| (on the thermal grid): one RGB
// pixel spans about f_thermal / f_rgb thermal pixels, so both edge maps have mean about 1 per
// RGB pixel.
// Loss: L = (1 / (B H W)) sum over the batch and pixels of (G * E)^2, G the 51-tap sigma-3
// Gaussian (cv::getGaussianKernel) applied separably with a zero border.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "heatnet/calib/camera_model.hpp"

namespace heatnet::gpu {
class Device;
}

namespace heatnet::calib {

// One RGB/thermal pair prepared for the loss: normalised as above.
struct LossPair {
  int width = 0, height = 0;            // RGB grid
  std::vector<float> grey;              // RGB as grey in [0, 1] (kept for the pyramid)
  std::vector<float> depth;             // metres, 0 = none
  std::vector<float> rgb_edge;          // |grad R| normalised, 0 unless it and its 4 neighbours have depth
  int thermal_width = 0, thermal_height = 0;
  std::vector<float> thermal;           // normalised thermal values
};

// How the sampled thermal edge map S is scaled against the RGB one A (E = A - k S):
// Fixed (LossConfig's default, the paper's; calibrate defaults to Centred): k = 1, only the
// constant normalisation above. Matched: per image, k = |G*A| / |G*S| at the current
// parameters, so the blurred maps have equal energy
// and an image's loss is 2 |G*A|^2 (1 - cos(G*A, G*S)). Centred: the same over G*A and G*S
// less their image means (2 |G*A - mean|^2 (1 - correlation)). With k fixed the energy
// |G*S|^2 depends on the parameters (how much thermal texture the RGB view covers, how far
// an RGB pixel reaches in the thermal image): on the synthetic rig k* = <G*A, G*S> / |G*S|^2
// is 0.5-0.7 at the truth, and the fixed loss shrinks fy by 1.5-2% (its x is held by the
// pixels that leave the thermal image, y is not); the scaled forms depend on where edges
// fall only.
enum class EdgeScale { Fixed, Matched, Centred };
// "fixed", "matched" or "centred"; anything else is a UsageError.
EdgeScale parse_edge_scale(const std::string& name);

// The matched loss of one image from uu = |G*A|^2, uw = <G*A, G*S>, ww = |G*S|^2 (sums over
// its pixels), and dL/dE expressed over G*A and G*E: G dL/dE = 2 (alpha G*A + beta G*E),
// the factor 1 / N apart (Fixed: alpha = 0, beta = 1).
struct MatchedScale {
  double loss = 0, alpha = 0, beta = 0;
};
MatchedScale matched_scale(double uu, double uw, double ww);

struct LossConfig {
  Pinhole K_rgb;
  EdgeScale edge_scale = EdgeScale::Fixed;
  int blur_taps = 51;
  double blur_sigma = 3;
};

// |grad| of an image by central differences (0 on the one-pixel border), sqrt(gx^2+gy^2+1e-6).
std::vector<float> edge_magnitude(const std::vector<float>& img, int width, int height);
// Zeroes the RGB edges A except where the pixel and its four neighbours have depth. The
// thermal edge |grad S| needs all five sampled, so an RGB edge on the rim of the depth (the
// skyline, a masked occlusion) has no thermal counterpart by construction and drags the
// thermal edges outward (a test skyline scene's minimum sat 0.3 px off the truth). The small
// synthetic rig's true-depth bias is not this one: it stays (blur_grey below).
// The rim is fixed by the depth, not by the parameters, so A stays constant for a stage.
void keep_edges_inside_depth(LossPair& p);
// The grey image blurred by a Gaussian of `sigma` pixels (replicated border; 0 or less: the
// image as is): the RGB brought to the thermal camera's resolution before its edges are taken.
// Thermal optics are soft (sigma 0.7 px in the synthetic world); sharp RGB edges against soft
// thermal ones bias the fine-scale loss. On the small synthetic rig, true depth, a run started
// at the truth drifts to fy -0.7%, ty +1.7 cm; with the thermal blur removed from the world it
// ends 0.09 px from the truth, not 0.19. Matching it on the RGB (RigFile::thermal_psf_px 0.7)
// brings true depth to 0.149-0.159 px over three seeds, but moves rotation along its valley
// with the principal point (0.58 deg on one seed; with SGBM 1.08 deg on another): off by
// default (ARCHITECTURE.md, calib).
std::vector<float> blur_grey(const std::vector<float>& grey, int width, int height, double sigma);
// Builds a LossPair from grey RGB in [0, 1], depth in metres and raw thermal counts.
// `focal_ratio` is f_rgb / f_thermal of the initial guess (the scale of the thermal edges).
LossPair make_loss_pair(const std::vector<float>& grey, const std::vector<float>& depth, int width, int height,
                        const std::vector<float>& thermal_raw, int thermal_width, int thermal_height,
                        double focal_ratio);
// The pair at half resolution (2x2 means of grey and thermal; depth: the mean where all four
// have depth, else 0; edges recomputed and renormalised); intrinsics follow scale_*(0.5).
LossPair downsample(const LossPair& p, double focal_ratio);
// Intrinsics of an image scaled by s (pixel centres stay pixel centres: c' = (c + 0.5) s - 0.5).
ThermalParams scale_params(const ThermalParams& p, double s);
Pinhole scale_pinhole(const Pinhole& K, double s);

// Double-precision reference: the loss over `pairs` and, if grad is given, dL/dparams.
double loss_reference(const std::vector<const LossPair*>& pairs, const ThermalParams& params,
                      const LossConfig& cfg, ParamVec* grad = nullptr);

// The GPU loss for batches of pairs of one size. Deterministic (fixed reduction trees).
class GpuLoss {
 public:
  GpuLoss(gpu::Device& device, int width, int height, int thermal_width, int thermal_height, int max_batch,
          LossConfig cfg);
  ~GpuLoss();
  GpuLoss(const GpuLoss&) = delete;
  GpuLoss& operator=(const GpuLoss&) = delete;
  // Uploads the batch (at most max_batch pairs, each of the sizes above). A slot whose pair
  // is the same object (by address) as last time is not uploaded again: a pair must not be
  // changed in place between calls, nor another pair built at a freed one's address.
  void set_batch(const std::vector<const LossPair*>& pairs);
  // Forgets which pairs the slots hold, so the next set_batch uploads every pair again: for
  // pairs rebuilt in place (the fixed support's renewals).
  void forget_uploads();
  // Whether this loss runs the fast kernels (texel reads, row layout: CPU devices) or the flat
  // storage-buffer ones (GPUs, HEATNET_CALIB_LEGACY=1).
  bool fast_kernels() const;
  // Whether its blur runs as ops::filter1d's vec4 passes (fast kernels with whole vec4 rows) or
  // as calib's own blur.comp (HEATNET_CALIB_BLUR_LEGACY=1); the same bits either way.
  bool ops_blur() const;
  // Loss of the current batch and, if grad is given, its 14 gradients.
  double evaluate(const ThermalParams& params, ParamVec* grad = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The loss over all of `pairs` (each batch of up to loss's max_batch weighted by its size) and,
// if grad is given, its gradient: for checks of the whole objective and L-BFGS stages. With
// all pairs in one batch, repeated calls upload nothing.
double loss_over_pairs(GpuLoss& loss, std::span<const LossPair> pairs, int max_batch, const ThermalParams& params,
                       ParamVec* grad = nullptr);

}  // namespace heatnet::calib
