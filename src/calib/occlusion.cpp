// Occlusion by a radius search on the thermal grid (calib/occlusion.hpp): a pixel is hidden
// when a clearly nearer surface's RGB pixel lands closer to it than its own neighbours do.
#include "heatnet/calib/occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "heatnet/error.hpp"

namespace heatnet::calib {

namespace {

// The smaller one-sided depth difference along a row or column: the surface's own slope.
double one_sided_slope(const std::vector<float>& depth, int W, int H, int x, int y, int dx, int dy) {
  const double z = depth[size_t(y) * W + x];
  double best = std::numeric_limits<double>::infinity();
  for (int s : {-1, 1}) {
    const int xx = x + s * dx, yy = y + s * dy;
    if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
    const double n = depth[size_t(yy) * W + xx];
    if (n > 0) best = std::min(best, std::abs(n - z));
  }
  return std::isfinite(best) ? best : 0.0;
}

}  // namespace

std::vector<uint8_t> occluded_pixels(const std::vector<float>& depth, int W, int H, const Pinhole& K,
                                     const ThermalParams& params, int Wt, int Ht) {
  if (depth.size() != size_t(W) * H) throw Error("occluded_pixels: depth size does not match the image");
  const Pose T = params.pose();
  std::vector<glm::dvec2> q(depth.size());
  std::vector<double> zt(depth.size(), 0.0);  // 0: no depth, or not in front of the thermal camera
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      if (!(depth[i] > 0)) continue;
      const glm::dvec3 X = back_project(K, x, y, depth[i]);
      if (project(params, X, q[i])) zt[i] = T.apply(X).z;
    }
  // The landing points bucketed by thermal pixel (counting sort), for the radius search.
  std::vector<int> start(size_t(Wt) * Ht + 1, 0), cell_of(depth.size(), -1);
  for (size_t i = 0; i < depth.size(); ++i) {
    if (!(zt[i] > 0)) continue;
    const long cx = long(std::floor(q[i].x)), cy = long(std::floor(q[i].y));
    if (cx < 0 || cy < 0 || cx >= Wt || cy >= Ht) continue;
    cell_of[i] = int(cy * Wt + cx);
    ++start[size_t(cell_of[i]) + 1];
  }
  for (size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> fill(start.begin(), start.end() - 1), members(size_t(start.back()));
  for (size_t i = 0; i < depth.size(); ++i)
    if (cell_of[i] >= 0) members[size_t(fill[size_t(cell_of[i])]++)] = int(i);

  std::vector<uint8_t> mask(depth.size(), 0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const size_t i = size_t(y) * W + x;
      if (cell_of[i] < 0) continue;
      // How far apart neighbouring RGB pixels land here (the median of the four, so one
      // neighbour across a silhouette does not count): a nearer surface's sample closer
      // than 3/4 of that lies over this pixel, a neighbour of its own surface does not.
      double dist[4];
      int n = 0;
      for (const auto& [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
        const size_t j = size_t(yy) * W + xx;
        if (zt[j] > 0) dist[n++] = glm::length(q[j] - q[i]);
      }
      if (n < 2) continue;
      for (int a = 1; a < n; ++a)  // insertion sort of at most four
        for (int b = a; b > 0 && dist[b] < dist[b - 1]; --b) std::swap(dist[b], dist[b - 1]);
      const double spacing = n % 2 ? dist[n / 2] : 0.5 * (dist[n / 2 - 1] + dist[n / 2]);
      const double radius = 0.75 * spacing;
      const double sx = one_sided_slope(depth, W, H, x, y, 1, 0), sy = one_sided_slope(depth, W, H, x, y, 0, 1);
      const double nearer = zt[i] - (0.03 * zt[i] + 4 * std::sqrt(sx * sx + sy * sy));
      const long cx = cell_of[i] % Wt, cy = cell_of[i] / Wt;
      for (long yy = std::max(0L, cy - 1); yy <= std::min(long(Ht) - 1, cy + 1) && !mask[i]; ++yy)
        for (long xx = std::max(0L, cx - 1); xx <= std::min(long(Wt) - 1, cx + 1) && !mask[i]; ++xx) {
          const size_t c = size_t(yy) * Wt + size_t(xx);
          for (int k = start[c]; k < start[c + 1]; ++k) {
            const size_t j = size_t(members[size_t(k)]);
            if (zt[j] < nearer && glm::length(q[j] - q[i]) < radius) {
              mask[i] = 1;
              break;
            }
          }
        }
    }
  return mask;
}

LossPair without_occluded(const LossPair& pair, const Pinhole& K, const ThermalParams& params) {
  const std::vector<uint8_t> m =
      occluded_pixels(pair.depth, pair.width, pair.height, K, params, pair.thermal_width, pair.thermal_height);
  LossPair p = pair;
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i]) p.depth[i] = 0;
  keep_edges_inside_depth(p);
  return p;
}

}  // namespace heatnet::calib
