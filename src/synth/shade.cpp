#include "synth/shade.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "synth/materials.hpp"
#include "synth/random.hpp"
#include "synth/shadows.hpp"
#include "synth/vistas_ids.hpp"

namespace heatnet::synth {

std::vector<uint8_t> vistas_labels(const Drive& d, const std::vector<Prim>& prims, const std::vector<Surface>& s) {
  std::vector<uint8_t> out(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i].prim == kSky) out[i] = vid::kSky;
    else if (s[i].prim == kGround) out[i] = ground_vistas(ground_at(d, s[i].world));
    else out[i] = prims[size_t(s[i].prim)].vistas;
  }
  return out;
}

namespace {

struct Light {
  glm::vec3 pos, dir, color;
  float power, cone;  // cone: cosine exponent (0 = omnidirectional)
};

// Night light sources: street lamps, the headlights of running cars, our own headlights.
std::vector<Light> night_lights(const std::vector<Prim>& prims, const View& view) {
  std::vector<Light> L;
  for (const auto& p : prims) {
    if (p.lamp) {
      bool sodium = (p.id % 3) != 0;
      L.push_back({p.c - glm::vec3(0, p.h.y + 0.05f, 0), {0, -1, 0}, sodium ? glm::vec3(1, 0.72f, 0.4f) : glm::vec3(0.9f, 0.95f, 1.0f), 30, 1});
    }
    if (p.headlights) {
      glm::vec3 fwd{std::sin(p.yaw), 0, std::cos(p.yaw)};
      glm::vec3 front = p.c + fwd * (p.h.z + 0.1f);
      L.push_back({front, glm::normalize(fwd + glm::vec3(0, -0.08f, 0)), glm::vec3(1, 0.97f, 0.9f), 60, 10});
    }
  }
  glm::vec3 ego = glm::vec3(view.pos) + glm::vec3(0, -0.9f, 0.6f);
  glm::vec3 fwd = glm::vec3(view.R_wc * glm::dvec3(0, 0, 1));
  L.push_back({ego, glm::normalize(fwd + glm::vec3(0, -0.06f, 0)), glm::vec3(1, 0.97f, 0.92f), 60, 12});
  return L;
}

glm::vec3 sky_colour(glm::vec3 dir, bool night, float overcast, uint64_t seed) {
  float el = std::clamp(dir.y, -0.2f, 1.f);
  if (night) return glm::mix(glm::vec3(0.030f, 0.024f, 0.02f), glm::vec3(0.004f, 0.005f, 0.010f), std::clamp(el * 4, 0.f, 1.f));
  glm::vec3 base = glm::mix(glm::vec3(0.80f, 0.85f, 0.92f), glm::vec3(0.30f, 0.48f, 0.85f), std::clamp(el * 2.5f, 0.f, 1.f));
  float cloud = fbm(dir.x / (el + 0.15f) * 2, dir.z / (el + 0.15f) * 2, seed);
  glm::vec3 clear = glm::mix(base, glm::vec3(0.92f), std::clamp((cloud - 0.55f) * 3, 0.f, 0.85f));
  return glm::mix(clear, glm::vec3(0.70f, 0.72f, 0.75f) * (0.9f + 0.2f * cloud), overcast);
}

}  // namespace

std::vector<uint8_t> shade_rgb(const Drive& d, const std::vector<Prim>& prims, const View& view,
                               const std::vector<Surface>& s, uint64_t noise_seed) {
  const int W = view.cam->width, H = view.cam->height;
  const auto& rays = *view.rays;
  glm::mat3 R(view.R_wc);
  std::vector<Light> lights;
  if (d.night) lights = night_lights(prims, view);
  GroundShadows shadows(d.night ? std::vector<Prim>{} : prims, d.sun_dir);
  cv::Mat img(H, W, CV_32FC3);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      size_t i = size_t(y) * W + x;
      const Surface& su = s[i];
      glm::vec3 dir = glm::normalize(R * glm::vec3(rays[i], 1.f)), c;
      if (su.prim == kSky) {
        c = sky_colour(dir, d.night, d.overcast, d.seed);
      } else {
        Look l = look_at(d, prims, su);
        glm::vec3 n = su.normal;
        if (glm::dot(n, dir) > 0) n = -n;
        glm::vec3 light;
        if (!d.night) {
          float direct = std::max(0.f, glm::dot(n, d.sun_dir)) * (1 - 0.85f * d.overcast);
          if (direct > 0 && n.y > 0.9f && su.world.y < 0.3f && shadows.shadowed(su.world)) direct = 0;
          light = glm::vec3(1.15f, 1.1f, 1.0f) * direct + glm::vec3(0.38f, 0.42f, 0.5f) * (1 + 0.6f * d.overcast) * (0.65f + 0.35f * n.y);
        } else {
          light = glm::vec3(0.010f, 0.011f, 0.016f) * (0.6f + 0.4f * n.y);
          for (const auto& L : lights) {
            glm::vec3 to = L.pos - su.world;
            float d2 = glm::dot(to, to);
            if (d2 > 60 * 60) continue;
            glm::vec3 u = to / std::sqrt(d2);
            float cosn = glm::dot(n, u);
            if (cosn <= 0) continue;
            float spot = L.cone > 0 ? std::pow(std::max(0.f, -glm::dot(u, L.dir)), L.cone) : 1.f;
            light += L.color * (L.power * spot * cosn / (d2 + 1.0f));
          }
        }
        c = l.albedo * light;
        if (l.glass) c += sky_colour(glm::reflect(dir, n), d.night, d.overcast, d.seed) * 0.25f;
        if (d.night) c += l.emission;
      }
      img.at<cv::Vec3f>(y, x) = {c.x, c.y, c.z};
    }
  float scale = W / 1920.f;
  Rng rng(noise_seed);
  if (d.night) {
    // Glare: every visible headlight and lamp blooms, with a horizontal streak.
    glm::mat3 Rcw = glm::transpose(R);
    cv::Mat glare = cv::Mat::zeros(H, W, CV_32FC3);
    for (size_t k = 0; k + 1 < lights.size(); ++k) {  // the last light is our own: no glare
      const Light& L = lights[k];
      glm::vec3 q = Rcw * (L.pos - glm::vec3(view.pos));
      if (q.z < 1.0f) continue;
      glm::dvec2 px = view.cam->project_normalised({q.x / q.z, q.y / q.z});
      int cx = int(std::lround(px.x)), cy = int(std::lround(px.y));
      if (cx < 0 || cy < 0 || cx >= W || cy >= H) continue;
      const Surface& at = s[size_t(cy) * W + cx];
      if (at.prim != kSky && at.depth < q.z - 0.6f) continue;  // hidden
      glm::vec3 to_cam = glm::normalize(glm::vec3(view.pos) - L.pos);
      float facing = L.cone > 0 ? std::pow(std::max(0.f, glm::dot(to_cam, L.dir)), 2.f) : 0.5f;
      float strength = 1.2f * facing * L.power / (q.z + 15.f), sigma = std::max(1.0f, 30 * scale) * (0.5f + facing);
      int r = int(4 * sigma);
      for (int yy = std::max(0, cy - r); yy < std::min(H, cy + r + 1); ++yy)
        for (int xx = std::max(0, cx - 4 * r); xx < std::min(W, cx + 4 * r + 1); ++xx) {
          float dx = float(xx - cx), dy = float(yy - cy), r2 = dx * dx + dy * dy;
          float v = std::exp(-r2 / (2 * sigma * sigma)) + 0.25f * std::exp(-std::sqrt(r2) / (1.5f * sigma)) +
                    0.15f * std::exp(-std::abs(dy) / std::max(0.7f, sigma * 0.1f)) * std::exp(-std::abs(dx) / (3 * sigma));
          auto& g = glare.at<cv::Vec3f>(yy, xx);
          g += cv::Vec3f(L.color.x, L.color.y, L.color.z) * (strength * v);
        }
    }
    img += glare;
    // Exposure, then shot and read noise (strong: short exposure, high gain), then lens blur.
    img *= 1.6f;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        auto& p = img.at<cv::Vec3f>(y, x);
        for (int k = 0; k < 3; ++k) p[k] = std::max(0.f, p[k] + float(rng.normal()) * (0.012f + 0.05f * std::sqrt(std::max(0.f, p[k]))));
      }
    cv::GaussianBlur(img, img, cv::Size(0, 0), std::max(0.6, 1.6 * scale * 4));
  } else {
    cv::GaussianBlur(img, img, cv::Size(0, 0), 0.5);
  }
  std::vector<uint8_t> out(size_t(W) * H * 3);
  float read = d.night ? 1.5f : 1.2f;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const auto& p = img.at<cv::Vec3f>(y, x);
      for (int k = 0; k < 3; ++k) {
        float v = 1 - std::exp(-1.4f * p[k]);         // soft shoulder instead of hard clipping
        v = std::pow(std::max(v, 0.f), 1 / 2.2f) * 255 + float(rng.normal()) * read;
        out[(size_t(y) * W + x) * 3 + k] = uint8_t(std::clamp(std::lround(v), 0l, 255l));
      }
    }
  return out;
}

std::vector<float> temperatures(const Drive& d, const std::vector<Prim>& prims, const View& view, const std::vector<Surface>& s) {
  const int W = view.cam->width, H = view.cam->height;
  const auto& rays = *view.rays;
  glm::mat3 R(view.R_wc);
  const float amb = d.night ? d.ambient_temp_night : d.ambient_temp_day;
  std::vector<float> T(size_t(W) * H);
  GroundShadows shadows(d.night ? std::vector<Prim>{} : prims, d.sun_dir);
  for (size_t i = 0; i < T.size(); ++i) {
    const Surface& su = s[i];
    if (su.prim == kSky) {
      glm::vec3 dir = glm::normalize(R * glm::vec3(rays[i], 1.f));
      float e = std::clamp(dir.y / 0.5f, 0.f, 1.f);
      T[i] = -12 + 12 * (1 - e) * (1 - e) + (d.night ? 0 : 1);
      continue;
    }
    Look l = look_at(d, prims, su);
    float sun = d.night ? 0 : std::max(0.f, glm::dot(su.normal, d.sun_dir)) * (1 - 0.85f * d.overcast);
    if (sun > 0 && su.normal.y > 0.9f && su.world.y < 0.3f && shadows.shadowed(su.world)) sun = 0;  // cooler in shade
    if (su.prim == kGround) {
      Ground g = ground_at(d, su.world);
      // Day/night offsets stay small (asphalt keeps its heat into the night), so thermal changes little.
      float base = g == Ground::Terrain ? (d.night ? amb + 0.5f : amb + 1) : (d.night ? amb + 4.5f : amb + 5);
      T[i] = base + sun * 1 + l.delta_t;
      continue;
    }
    const Prim& p = prims[size_t(su.prim)];
    // Leaves stay near air temperature (transpiration); people regulate theirs: no sun load.
    bool no_sun = p.tex == Tex::Skin || p.tex == Tex::Cloth || p.tex == Tex::Foliage;
    T[i] = (d.night ? p.temp_night : p.temp_day) + (no_sun ? 0.f : sun * 1.5f) + l.delta_t;
  }
  (void)H;
  return T;
}

std::vector<uint16_t> thermal_counts(const std::vector<float>& temps, int W, int H, uint64_t drive_seed, uint64_t noise_seed) {
  cv::Mat t(H, W, CV_32F, const_cast<float*>(temps.data())), b;
  cv::GaussianBlur(t, b, cv::Size(0, 0), 0.7);  // thermal optics are soft
  Rng fpn(mix(drive_seed, 0xf9));
  std::vector<float> column(static_cast<size_t>(W));
  for (auto& c : column) c = float(fpn.normal() * 4.0);
  Rng rng(noise_seed);
  std::vector<uint16_t> out(size_t(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      float rx = (x - W * 0.5f) / W, ry = (y - H * 0.5f) / H;
      double v = kCountsAt0C + kCountsPerDegree * b.at<float>(y, x) + column[size_t(x)] - 40 * (rx * rx + ry * ry) + rng.normal() * 6;
      out[size_t(y) * W + x] = uint16_t(std::clamp(std::lround(v), 1l, 65535l));
    }
  return out;
}

}  // namespace heatnet::synth
