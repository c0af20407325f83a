// conv2d entry points: argument checks, output allocation, and the choice of path.
#include "heatnet/ops/conv2d.hpp"

#include <string>

#include "heatnet/error.hpp"
#include "ops/conv2d_internal.hpp"

namespace heatnet::ops {
namespace {

void check_f32_rank4(const Tensor& t, const char* what) {
  if (!t.defined()) throw InputError(std::string("conv2d: ") + what + " is undefined");
  if (t.dtype() != DType::F32) throw InputError(std::string("conv2d: ") + what + " must be f32");
  if (t.rank() != 4)
    throw InputError(std::string("conv2d: ") + what + " must be 4-D, got " + shape_string(t.shape()));
  if (t.numel() == 0) throw InputError(std::string("conv2d: ") + what + " is empty");
}

conv::Geometry checked(const Tensor& x, const Tensor& w, const Conv2dParams& p) {
  check_f32_rank4(x, "input");
  check_f32_rank4(w, "weight");
  if (x.dim(1) != w.dim(1))
    throw InputError("conv2d: input " + shape_string(x.shape()) + " has " + std::to_string(x.dim(1)) +
                     " channels, weight " + shape_string(w.shape()) + " expects " + std::to_string(w.dim(1)));
  if (p.stride_h < 1 || p.stride_w < 1 || p.dilation_h < 1 || p.dilation_w < 1 || p.pad_h < 0 || p.pad_w < 0)
    throw InputError("conv2d: strides and dilations must be >= 1 and padding >= 0");
  if (&x.storage()->device() != &w.storage()->device())
    throw InputError("conv2d: input and weight live on different devices");
  return conv::geometry(x.shape(), w.shape(), p);
}

}  // namespace

const char* conv_path_name(ConvPath path) {
  switch (path) {
    case ConvPath::Auto: return "auto";
    case ConvPath::Reference: return "reference";
    case ConvPath::CpuDevice: return "cpu-device";
    case ConvPath::Gpu: return "gpu";
  }
  return "?";
}

ConvPath resolve_conv_path(ConvPath path, const gpu::Device& device) {
  if (path != ConvPath::Auto) return path;
  return device.profile().is_cpu ? ConvPath::CpuDevice : ConvPath::Gpu;
}

int64_t conv2d_out_size(int64_t in, int64_t kernel, int stride, int pad, int dilation) {
  int64_t span = in + 2 * int64_t(pad) - int64_t(dilation) * (kernel - 1) - 1;
  if (span < 0)
    throw InputError("conv2d: a kernel of " + std::to_string(kernel) + " (dilation " + std::to_string(dilation) +
                     ") does not fit an input of " + std::to_string(in) + " with padding " + std::to_string(pad));
  return span / stride + 1;
}

double conv2d_flops(const Shape& x, const Shape& w, const Conv2dParams& p) {
  int64_t P = conv2d_out_size(x[2], w[2], p.stride_h, p.pad_h, p.dilation_h);
  int64_t Q = conv2d_out_size(x[3], w[3], p.stride_w, p.pad_w, p.dilation_w);
  return 2.0 * double(x[0]) * double(w[0]) * double(P * Q) * double(w[1] * w[2] * w[3]);
}

Tensor conv2d(const Tensor& x, const Tensor& w, const Tensor* bias, const Conv2dParams& params, ConvPath path) {
  conv::Geometry g = checked(x, w, params);
  if (bias && (!bias->defined() || bias->dtype() != DType::F32 || bias->shape() != Shape{g.K}))
    throw InputError("conv2d: bias must be f32 of shape [" + std::to_string(g.K) + "]");
  Tensor y(x.storage()->device(), {g.N, g.K, g.P, g.Q});
  switch (resolve_conv_path(path, x.storage()->device())) {
    case ConvPath::Reference: conv::reference_forward(g, x, w, bias, y); break;
    case ConvPath::CpuDevice: conv::cpu_forward(g, x, w, bias, y); break;
    default: conv::gpu_forward(g, x, w, bias, y); break;
  }
  return y;
}

Conv2dGrads conv2d_backward(const Tensor& grad_out, const Tensor& x, const Tensor& w, bool need_input,
                            bool need_weight, bool need_bias, const Conv2dParams& params, ConvPath path) {
  conv::Geometry g = checked(x, w, params);
  check_f32_rank4(grad_out, "grad_out");
  if (grad_out.shape() != Shape{g.N, g.K, g.P, g.Q})
    throw InputError("conv2d_backward: grad_out is " + shape_string(grad_out.shape()) + ", the output is " +
                     shape_string({g.N, g.K, g.P, g.Q}));
  gpu::Device& dev = x.storage()->device();
  ConvPath p = resolve_conv_path(path, dev);
  Conv2dGrads out;
  if (need_input) {
    out.grad_input = Tensor(dev, x.shape());
    switch (p) {
      case ConvPath::Reference: conv::reference_grad_input(g, grad_out, w, out.grad_input); break;
      case ConvPath::CpuDevice: conv::cpu_grad_input(g, grad_out, w, out.grad_input); break;
      default: conv::gpu_grad_input(g, grad_out, w, out.grad_input); break;
    }
  }
  if (need_weight) {
    out.grad_weight = Tensor(dev, w.shape());
    switch (p) {
      case ConvPath::Reference: conv::reference_grad_weight(g, grad_out, x, out.grad_weight); break;
      case ConvPath::CpuDevice: conv::cpu_grad_weight(g, grad_out, x, out.grad_weight); break;
      default: conv::gpu_grad_weight(g, grad_out, x, out.grad_weight); break;
    }
  }
  if (need_bias) out.grad_bias = conv::bias_grad(grad_out);
  return out;
}

}  // namespace heatnet::ops
