#pragma once
// Separable image filters on (N, C, H, W) float32 tensors, each channel on its own, as OpenCV
// computes them (correlation: out(x) = sum_t k[t] in(x + t - r)), with their adjoints for the
// backward pass. Borders as OpenCV's: Zero = BORDER_CONSTANT 0, Replicate = BORDER_REPLICATE,
// Reflect101 = BORDER_REFLECT_101 (gfedcb|abcdefgh|gfedcba, OpenCV's default), folded
// repeatedly when the filter is wider than the image.
#include <cstdint>
#include <vector>

#include "heatnet/tensor/tensor.hpp"

namespace heatnet::ops {

enum class Border : uint8_t { Zero, Replicate, Reflect101 };
enum class Axis : uint8_t { X, Y };  // X along width (dim 3), Y along height (dim 2)

// One 1-D correlation along `axis` with an odd number of taps centred on the pixel.
Tensor filter1d(const Tensor& x, const std::vector<float>& taps, Axis axis, Border border);
// Its adjoint (the transpose of the linear map): the gradient to x given the output's.
Tensor filter1d_adjoint(const Tensor& grad_out, const std::vector<float>& taps, Axis axis, Border border);

// cv::getGaussianKernel(ksize, sigma) in double: odd ksize, sigma <= 0 picks
// 0.3 ((ksize - 1) / 2 - 1) + 0.8, and ksize <= 7 with sigma <= 0 uses OpenCV's fixed tables.
std::vector<double> gaussian_kernel(int ksize, double sigma);

// cv::GaussianBlur with a square ksize x ksize aperture (x pass, then y pass), and its adjoint.
Tensor gaussian_blur(const Tensor& x, int ksize, double sigma, Border border = Border::Reflect101);
Tensor gaussian_blur_backward(const Tensor& grad_out, int ksize, double sigma, Border border = Border::Reflect101);

// cv::Sobel(ksize 3, scale 1) first derivative along `axis`: [-1 0 1] along it, [1 2 1] across.
Tensor sobel(const Tensor& x, Axis axis, Border border = Border::Reflect101);
Tensor sobel_backward(const Tensor& grad_out, Axis axis, Border border = Border::Reflect101);

// Central difference (in(x + 1) - in(x - 1)) / 2 along `axis`, with the same borders.
Tensor central_difference(const Tensor& x, Axis axis, Border border = Border::Replicate);
Tensor central_difference_backward(const Tensor& grad_out, Axis axis, Border border = Border::Replicate);

}  // namespace heatnet::ops
