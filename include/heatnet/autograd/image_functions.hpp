#pragma once
// Differentiable image operations on Vars: bilinear grid sampling (gradients to the image and
// to the grid) and the filters of the calibration loss.
#include "heatnet/autograd/var.hpp"
#include "heatnet/ops/image_filters.hpp"

namespace heatnet::autograd {

Var grid_sample(const Var& input, const Var& grid, bool align_corners = false);
Var gaussian_blur(const Var& x, int ksize, double sigma, ops::Border border = ops::Border::Reflect101);
Var sobel(const Var& x, ops::Axis axis, ops::Border border = ops::Border::Reflect101);
Var central_difference(const Var& x, ops::Axis axis, ops::Border border = ops::Border::Replicate);

}  // namespace heatnet::autograd
