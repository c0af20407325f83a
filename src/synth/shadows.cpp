#include "synth/shadows.hpp"

#include <algorithm>
#include <cmath>

namespace heatnet::synth {

namespace {
float cross(glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Andrew's monotone chain; counter-clockwise, no repeated end point.
std::vector<glm::vec2> convex_hull(std::vector<glm::vec2> p) {
  std::sort(p.begin(), p.end(), [](glm::vec2 a, glm::vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  std::vector<glm::vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}
}  // namespace

GroundShadows::GroundShadows(const std::vector<Prim>& prims, glm::vec3 sun) {
  if (sun.y < 0.05f) return;
  float zmin = 1e30f, zmax = -1e30f;
  for (const auto& p : prims) {
    // Low slabs (curbs, sidewalks) would shadow themselves; cut-outs are mostly holes.
    float top = p.c.y + p.h.y;  // box: centre + half height; cylinder: base + height
    if (top < 0.3f || p.cut != Cut::None) continue;
    glm::vec3 lo = -p.h, hi = p.h;
    if (p.shape == Shape::Cylinder) lo = {-p.h.x, 0, -p.h.x}, hi = {p.h.x, p.h.y, p.h.x};
    std::vector<glm::vec2> pts;
    for (int i = 0; i < 8; ++i) {
      glm::vec3 q{i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z};
      glm::vec3 w = p.c + glm::vec3(p.cos_yaw * q.x + p.sin_yaw * q.z, q.y, -p.sin_yaw * q.x + p.cos_yaw * q.z);
      w -= sun * (std::max(w.y, 0.f) / sun.y);
      pts.push_back({w.x, w.z});
    }
    Poly poly;
    poly.hull = convex_hull(pts);
    poly.lo = poly.hi = poly.hull[0];
    for (auto v : poly.hull) poly.lo = glm::min(poly.lo, v), poly.hi = glm::max(poly.hi, v);
    zmin = std::min(zmin, poly.lo.y);
    zmax = std::max(zmax, poly.hi.y);
    polys_.push_back(std::move(poly));
  }
  if (polys_.empty()) return;
  z0_ = zmin;
  bins_.resize(size_t((zmax - zmin) / kBin) + 1);
  for (int i = 0; i < int(polys_.size()); ++i)
    for (size_t b = size_t((polys_[size_t(i)].lo.y - z0_) / kBin); b <= size_t((polys_[size_t(i)].hi.y - z0_) / kBin) && b < bins_.size(); ++b)
      bins_[b].push_back(i);
}

bool GroundShadows::shadowed(glm::vec3 w) const {
  if (bins_.empty() || w.z < z0_) return false;
  size_t b = size_t((w.z - z0_) / kBin);
  if (b >= bins_.size()) return false;
  glm::vec2 q{w.x, w.z};
  for (int i : bins_[b]) {
    const Poly& p = polys_[size_t(i)];
    if (q.x < p.lo.x || q.y < p.lo.y || q.x > p.hi.x || q.y > p.hi.y) continue;
    bool inside = true;
    for (size_t k = 0; k < p.hull.size() && inside; ++k) inside = cross(p.hull[k], p.hull[(k + 1) % p.hull.size()], q) >= 0;
    if (inside) return true;
  }
  return false;
}

}  // namespace heatnet::synth
