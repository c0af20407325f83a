#include "heatnet/autograd/image_functions.hpp"

#include "heatnet/ops/grid_sample.hpp"

namespace heatnet::autograd {

Var grid_sample(const Var& input, const Var& grid, bool align_corners) {
  Tensor x = input.value(), g = grid.value();
  bool need_x = input.requires_grad(), need_g = grid.requires_grad();
  return record(ops::grid_sample(x, g, align_corners), {input, grid},
                [x, g, align_corners, need_x, need_g](const Tensor& go) {
                  return std::vector<Tensor>{
                      need_x ? ops::grid_sample_backward_input(go, g, x.shape(), align_corners) : Tensor(),
                      need_g ? ops::grid_sample_backward_grid(go, x, g, align_corners) : Tensor()};
                },
                "grid_sample");
}

Var gaussian_blur(const Var& x, int ksize, double sigma, ops::Border border) {
  return record(ops::gaussian_blur(x.value(), ksize, sigma, border), {x},
                [ksize, sigma, border](const Tensor& g) {
                  return std::vector<Tensor>{ops::gaussian_blur_backward(g, ksize, sigma, border)};
                },
                "gaussian_blur");
}

Var sobel(const Var& x, ops::Axis axis, ops::Border border) {
  return record(ops::sobel(x.value(), axis, border), {x},
                [axis, border](const Tensor& g) { return std::vector<Tensor>{ops::sobel_backward(g, axis, border)}; },
                "sobel");
}

Var central_difference(const Var& x, ops::Axis axis, ops::Border border) {
  return record(ops::central_difference(x.value(), axis, border), {x},
                [axis, border](const Tensor& g) {
                  return std::vector<Tensor>{ops::central_difference_backward(g, axis, border)};
                },
                "central_difference");
}

}  // namespace heatnet::autograd
