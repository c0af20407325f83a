// A fixed support for the loss (calib/view_support.hpp): keep the pixels landing inside.
#include "heatnet/calib/view_support.hpp"

#include "heatnet/error.hpp"

namespace heatnet::calib {

LossPair within_view(const LossPair& pair, const Pinhole& K, const ThermalParams& params, double margin) {
  if (pair.depth.size() != size_t(pair.width) * pair.height) throw Error("within_view: depth size does not match the image");
  LossPair p = pair;
  const double x_max = pair.thermal_width - 1 - margin, y_max = pair.thermal_height - 1 - margin;
  for (int y = 0; y < pair.height; ++y)
    for (int x = 0; x < pair.width; ++x) {
      const size_t i = size_t(y) * pair.width + x;
      if (!(p.depth[i] > 0)) continue;
      glm::dvec2 q;
      const bool inside = project(params, back_project(K, x, y, p.depth[i]), q) && q.x >= margin && q.y >= margin &&
                          q.x <= x_max && q.y <= y_max;
      if (!inside) p.depth[i] = 0;
    }
  keep_edges_inside_depth(p);
  return p;
}

}  // namespace heatnet::calib
