#include "synth/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace heatnet::synth {

namespace {

constexpr int kTile = 16;
constexpr float kNear = 0.05f;

float seg_dist(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  glm::vec2 ab = b - a;
  float t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.f, 1.f);
  return glm::length(p - (a + t * ab));
}

// True where a cut-out primitive has material at local point q (q relative to its centre).
bool solid(const Prim& p, glm::vec3 q) {
  switch (p.cut) {
    case Cut::None: return true;
    case Cut::Lattice: {  // slats 10 cm wide with 4 cm gaps, rails near top and bottom
      float y = q.y + p.h.y;
      if (std::abs(y - 0.25f) < 0.05f || std::abs(y - (2 * p.h.y - 0.2f)) < 0.05f) return true;
      float u = std::fmod(q.z + 1000.f, 0.14f);
      return u < 0.10f;
    }
    case Cut::Rail: {  // a band on posts every 2 m
      float y = q.y + p.h.y;
      if (y > 0.45f) return true;
      return std::fmod(q.z + 1000.f, 2.0f) < 0.1f;
    }
    case Cut::Bicycle: {  // two wheels and a diamond frame in the local (z, y) plane
      glm::vec2 s{q.z, q.y};
      const glm::vec2 rear{-0.55f, -0.16f}, front{0.55f, -0.16f};
      const float r = 0.33f;
      if (std::abs(glm::length(s - rear) - r) < 0.04f || std::abs(glm::length(s - front) - r) < 0.04f) return true;
      const glm::vec2 bb{0.0f, -0.1f}, seat{-0.2f, 0.3f}, head{0.42f, 0.3f}, bar{0.45f, 0.45f};
      const float w = 0.035f;
      return seg_dist(s, rear, bb) < w || seg_dist(s, bb, seat) < w || seg_dist(s, seat, head) < w ||
             seg_dist(s, bb, head) < w || seg_dist(s, head, front) < w || seg_dist(s, head, bar) < w ||
             seg_dist(s, rear, seat) < w || seg_dist(s, seat + glm::vec2(-0.05f, 0.1f), seat) < w;
    }
  }
  return true;
}

// Ray (o, d) in the primitive's frame: nearest t > kNear with the local normal.
bool hit_local(const Prim& p, glm::vec3 o, glm::vec3 d, float& t_out, glm::vec3& n_out) {
  switch (p.shape) {
    case Shape::Box: {
      float t0 = -std::numeric_limits<float>::infinity(), t1 = std::numeric_limits<float>::infinity();
      int axis = 0;
      float sign = 1;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < 1e-9f) {
          if (std::abs(o[a]) > p.h[a]) return false;
          continue;
        }
        float inv = 1.0f / d[a], ta = (-p.h[a] - o[a]) * inv, tb = (p.h[a] - o[a]) * inv;
        float s = -1;
        if (ta > tb) std::swap(ta, tb), s = 1;
        if (ta > t0) t0 = ta, axis = a, sign = s;
        t1 = std::min(t1, tb);
      }
      if (t0 > t1 || t0 < kNear) return false;  // inside a box (t0 < near) counts as no hit
      t_out = t0;
      n_out = glm::vec3(0);
      n_out[axis] = sign;
      return true;
    }
    case Shape::Cylinder: {  // base at origin, axis +y, radius h.x, height h.y
      float a = d.x * d.x + d.z * d.z, b = o.x * d.x + o.z * d.z, c = o.x * o.x + o.z * o.z - p.h.x * p.h.x;
      float best = std::numeric_limits<float>::infinity();
      if (a > 1e-12f) {
        float disc = b * b - a * c;
        if (disc >= 0) {
          float t = (-b - std::sqrt(disc)) / a;
          float y = o.y + t * d.y;
          if (t > kNear && y >= 0 && y <= p.h.y) best = t, n_out = glm::normalize(glm::vec3(o.x + t * d.x, 0, o.z + t * d.z));
        }
      }
      if (std::abs(d.y) > 1e-9f) {  // caps
        for (float cap : {0.f, p.h.y}) {
          float t = (cap - o.y) / d.y;
          glm::vec3 q = o + t * d;
          if (t > kNear && t < best && q.x * q.x + q.z * q.z <= p.h.x * p.h.x) best = t, n_out = {0, cap > 0 ? 1.f : -1.f, 0};
        }
      }
      if (!std::isfinite(best)) return false;
      t_out = best;
      return true;
    }
    case Shape::Ellipsoid: {
      glm::vec3 os = o / p.h, ds = d / p.h;
      float a = glm::dot(ds, ds), b = glm::dot(os, ds), c = glm::dot(os, os) - 1;
      float disc = b * b - a * c;
      if (disc < 0) return false;
      float t = (-b - std::sqrt(disc)) / a;
      if (t < kNear) return false;
      t_out = t;
      n_out = glm::normalize((o + t * d) / (p.h * p.h));
      return true;
    }
  }
  return false;
}

// Local frame: origin at c, rotated by -yaw about y.
glm::vec3 to_local(const Prim& p, glm::vec3 v, bool point) {
  if (point) v -= p.c;
  float c = p.cos_yaw, s = p.sin_yaw;
  return {c * v.x - s * v.z, v.y, s * v.x + c * v.z};
}
glm::vec3 to_world_dir(const Prim& p, glm::vec3 v) {
  float c = p.cos_yaw, s = p.sin_yaw;
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}

// The 8 corners of a primitive's bounds, in the world.
void corners(const Prim& p, glm::vec3 out[8]) {
  glm::vec3 lo = -p.h, hi = p.h;
  if (p.shape == Shape::Cylinder) lo = {-p.h.x, 0, -p.h.x}, hi = {p.h.x, p.h.y, p.h.x};
  for (int i = 0; i < 8; ++i) {
    glm::vec3 q{i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z};
    out[i] = p.c + to_world_dir(p, q);
  }
}

}  // namespace

std::vector<glm::vec2> ray_table(const Camera& cam) {
  std::vector<glm::vec2> rays(size_t(cam.width) * cam.height);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      auto n = cam.unproject({double(x), double(y)});
      rays[size_t(y) * cam.width + x] = {float(n.x), float(n.y)};
    }
  return rays;
}

std::vector<Prim> prims_at(const Drive& d, double t, double z_cam) {
  std::vector<Prim> out;
  out.reserve(d.prims.size() / 2);
  for (const auto& p : d.prims) {
    Prim q = p;
    q.c += q.vel * float(t);
    q.cos_yaw = std::cos(q.yaw);
    q.sin_yaw = std::sin(q.yaw);
    float reach = std::max({q.h.x, q.h.y, q.h.z});
    if (q.c.z + reach < z_cam - 2 || q.c.z - reach > z_cam + 160) continue;
    out.push_back(q);
  }
  return out;
}

void raycast(const View& view, const std::vector<Prim>& prims, std::vector<Surface>& out) {
  const Camera& cam = *view.cam;
  const int W = cam.width, H = cam.height, tw = (W + kTile - 1) / kTile, th = (H + kTile - 1) / kTile;
  const auto& rays = *view.rays;
  glm::mat3 R_wc(view.R_wc), R_cw = glm::transpose(R_wc);
  glm::vec3 pos(view.pos);

  // Each tile's bounds in normalised coordinates.
  std::vector<glm::vec4> tile_box(size_t(tw) * th, glm::vec4(1e30f, 1e30f, -1e30f, -1e30f));
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      auto& b = tile_box[size_t(y / kTile) * tw + x / kTile];
      glm::vec2 r = rays[size_t(y) * W + x];
      b = {std::min(b.x, r.x), std::min(b.y, r.y), std::max(b.z, r.x), std::max(b.w, r.y)};
    }
  // Primitive -> tiles whose bounds its projected bounds overlap.
  std::vector<std::vector<int>> tile_prims(tile_box.size());
  for (int i = 0; i < int(prims.size()); ++i) {
    glm::vec3 c[8];
    corners(prims[i], c);
    glm::vec4 pb(1e30f, 1e30f, -1e30f, -1e30f);
    bool behind = true, crosses = false;
    for (auto& w : c) {
      glm::vec3 q = R_cw * (w - pos);
      if (q.z > kNear) behind = false;
      else {
        crosses = true;
        continue;
      }
      glm::vec2 n{q.x / q.z, q.y / q.z};
      pb = {std::min(pb.x, n.x), std::min(pb.y, n.y), std::max(pb.z, n.x), std::max(pb.w, n.y)};
    }
    if (behind) continue;
    for (size_t t = 0; t < tile_box.size(); ++t) {
      const auto& b = tile_box[t];
      if (crosses || (pb.x <= b.z && pb.z >= b.x && pb.y <= b.w && pb.w >= b.y)) tile_prims[t].push_back(i);
    }
  }

  out.assign(size_t(W) * H, Surface{});
  for (int ty = 0; ty < th; ++ty)
    for (int tx = 0; tx < tw; ++tx) {
      const auto& list = tile_prims[size_t(ty) * tw + tx];
      for (int y = ty * kTile; y < std::min(H, (ty + 1) * kTile); ++y)
        for (int x = tx * kTile; x < std::min(W, (tx + 1) * kTile); ++x) {
          glm::vec2 r = rays[size_t(y) * W + x];
          glm::vec3 d = R_wc * glm::vec3(r.x, r.y, 1.0f);  // unnormalised: t is camera depth
          Surface& s = out[size_t(y) * W + x];
          float best = 1e30f;
          if (d.y < -1e-6f) {  // the ground plane y = 0
            float t = -pos.y / d.y;
            if (t > kNear && t < 400) {
              best = t;
              s.prim = kGround;
              s.world = pos + t * d;
              s.local = s.world;
              s.normal = {0, 1, 0};
            }
          }
          for (int i : list) {
            const Prim& p = prims[i];
            glm::vec3 o = to_local(p, pos, true), dl = to_local(p, d, false);
            float t;
            glm::vec3 n;
            if (!hit_local(p, o, dl, t, n) || t >= best) continue;
            glm::vec3 q = o + t * dl;
            if (p.cut != Cut::None && !solid(p, q)) continue;
            best = t;
            s.prim = i;
            s.local = q;
            s.world = pos + t * d;
            s.normal = to_world_dir(p, n);
          }
          if (s.prim != kSky) s.depth = best;
        }
    }
}

}  // namespace heatnet::synth
