// Scheduling and file layout for `heatnet synth`. Each frame is one job with its own seeds, so
// threads may take jobs in any order and the bytes written stay the same.
#include "heatnet/synth/synth.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "heatnet/data/classes.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/io/npy.hpp"
#include "heatnet/synth/rig.hpp"
#include "synth/random.hpp"
#include "synth/raycast.hpp"
#include "synth/shade.hpp"
#include "synth/vistas_ids.hpp"

namespace heatnet::synth {

namespace fs = std::filesystem;

Preset preset_by_name(const std::string& name) {
  Preset p;
  p.name = name;
  if (name == "tiny") {
    p.scale = 0.125;
    p.frames_per_drive = 3;
    p.test_per_split = 2;
    p.vistas_train = 3;
    p.vistas_val = 1;
    p.mf_per_split = 2;
  } else if (name == "small") {
    p.scale = 0.25;
    p.day_seqs = 2;
    p.night_seqs = 2;
    p.drives_per_seq = 2;
    p.frames_per_drive = 40;
    p.test_per_split = 16;
    p.vistas_train = 60;
    p.vistas_val = 20;
    p.mf_per_split = 40;
  } else if (name == "full") {
    // Authors' image sizes; frame counts kept moderate (about 9 MB and 2-3 s per train frame here).
    p.scale = 1.0;
    p.day_seqs = 2;
    p.night_seqs = 2;
    p.drives_per_seq = 2;
    p.frames_per_drive = 50;
    p.test_per_split = 32;
    p.vistas_train = 200;
    p.vistas_val = 50;
    p.mf_per_split = 100;
  } else {
    throw UsageError("unknown preset '" + name + "' (tiny, small or full)");
  }
  return p;
}

namespace {

constexpr double kEgoSpeed = 10;  // m/s

struct Cameras {
  Rig rig;
  Camera mf;
  std::vector<glm::vec2> left_rays, thermal_rays, mf_rays;
};

glm::dmat3 camera_rotation(double pitch, double yaw) {
  glm::dmat3 base(glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));  // x right, y down, z forward
  glm::dmat3 rx(glm::dvec3(1, 0, 0), glm::dvec3(0, std::cos(pitch), -std::sin(pitch)), glm::dvec3(0, std::sin(pitch), std::cos(pitch)));
  glm::dmat3 ry(glm::dvec3(std::cos(yaw), 0, -std::sin(yaw)), glm::dvec3(0, 1, 0), glm::dvec3(std::sin(yaw), 0, std::cos(yaw)));
  return base * ry * rx;
}

// The left camera's view at frame f of a drive.
View left_view(const Drive& d, int f, const Cameras& cams) {
  View v;
  v.cam = &cams.rig.left;
  v.rays = &cams.left_rays;
  double phase = double(d.seed % 1000);
  v.pos = {d.cam_x + 0.15 * std::sin(f * 0.3 + phase), d.cam_height, f * d.step};
  v.R_wc = camera_rotation(d.pitch + 0.004 * std::sin(f * 0.7 + phase), 0.012 * std::sin(f * 0.21 + phase));
  return v;
}

View other_view(const View& left, const Camera& cam, const std::vector<glm::vec2>& rays, const Pose& from_left) {
  View v;
  v.cam = &cam;
  v.rays = &rays;
  glm::dmat3 Rt = glm::transpose(from_left.R);
  v.pos = left.pos + left.R_wc * (-(Rt * from_left.t));
  v.R_wc = left.R_wc * Rt;
  return v;
}

io::Image rgb_image(int w, int h, std::vector<uint8_t> px) {
  io::Image im;
  im.width = w;
  im.height = h;
  im.channels = 3;
  im.u8 = std::move(px);
  return im;
}
io::Image grey8(int w, int h, std::vector<uint8_t> px) {
  io::Image im;
  im.width = w;
  im.height = h;
  im.u8 = std::move(px);
  return im;
}
io::Image grey16(int w, int h, std::vector<uint16_t> px) {
  io::Image im;
  im.width = w;
  im.height = h;
  im.bits = 16;
  im.u16 = std::move(px);
  return im;
}

std::vector<uint8_t> to_fr13(const std::vector<uint8_t>& vistas) {
  std::vector<uint8_t> out(vistas.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = data::vistas_to_fr13(vistas[i]);
  return out;
}

std::vector<float> depths(const std::vector<Surface>& s) {
  std::vector<float> d(s.size());
  for (size_t i = 0; i < s.size(); ++i) d[i] = s[i].depth;
  return d;
}

// Everything one time step of a drive gives: left RGB, labels, depth, and optionally the
// right RGB and the raw + aligned thermal.
struct FrameOut {
  std::vector<uint8_t> left, right, vistas;
  std::vector<float> depth;
  std::vector<uint16_t> raw, aligned;
};

FrameOut render(const Drive& d, int f, const Cameras& cams, bool stereo, bool thermal, uint64_t noise) {
  FrameOut o;
  View lv = left_view(d, f, cams);
  auto prims = prims_at(d, f * d.step / kEgoSpeed, lv.pos.z);
  std::vector<Surface> s;
  raycast(lv, prims, s);
  o.left = shade_rgb(d, prims, lv, s, mix(noise, 1));
  o.vistas = vistas_labels(d, prims, s);
  o.depth = depths(s);
  if (stereo) {
    View rv = other_view(lv, cams.rig.right, cams.left_rays, cams.rig.right_from_left);
    std::vector<Surface> sr;
    raycast(rv, prims, sr);
    o.right = shade_rgb(d, prims, rv, sr, mix(noise, 2));
  }
  if (thermal) {
    View tv = other_view(lv, cams.rig.thermal, cams.thermal_rays, cams.rig.thermal_from_left);
    std::vector<Surface> st;
    raycast(tv, prims, st);
    o.raw = thermal_counts(temperatures(d, prims, tv, st), cams.rig.thermal.width, cams.rig.thermal.height, d.seed, mix(noise, 3));
    o.aligned = warp_thermal_to_left(cams.rig, o.raw, o.depth);
  }
  return o;
}

// Freiburg-style stamp "<secs>_<nsecs><digit>" (the authors' names append one digit).
std::string stamp(uint64_t drive_key, int f) {
  uint64_t ns = 1570722000ull * 1000000000ull + (drive_key % 100000) * 3600ull * 1000000000ull + uint64_t(f) * 200000000ull +
                (mix(drive_key, uint64_t(f)) % 1000000ull);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%llu_%09llu0", (unsigned long long)(ns / 1000000000ull), (unsigned long long)(ns % 1000000000ull));
  return buf;
}

}  // namespace

DebugFrame render_debug_frame(const std::string& preset, uint64_t seed, bool night, int frame, double k) {
  Preset p = preset_by_name(preset);
  Cameras cams;
  cams.rig = make_rig(p.scale, seed);
  cams.rig.thermal = cams.rig.thermal.scaled(k);
  cams.left_rays = ray_table(cams.rig.left);
  cams.thermal_rays = ray_table(cams.rig.thermal);
  Drive d = generate_drive(mix(seed, 0xdeb), night, frame + 1);
  View lv = left_view(d, frame, cams);
  auto prims = prims_at(d, frame * d.step / kEgoSpeed, lv.pos.z);
  std::vector<Surface> sl, st;
  raycast(lv, prims, sl);
  View tv = other_view(lv, cams.rig.thermal, cams.thermal_rays, cams.rig.thermal_from_left);
  raycast(tv, prims, st);
  DebugFrame f;
  f.rig = cams.rig;
  f.left_labels = to_fr13(vistas_labels(d, prims, sl));
  f.thermal_labels = to_fr13(vistas_labels(d, prims, st));
  f.depth = depths(sl);
  f.thermal_raw = thermal_counts(temperatures(d, prims, tv, st), cams.rig.thermal.width, cams.rig.thermal.height, d.seed, 1);
  return f;
}

SynthStats run_synth(const SynthOptions& opt) {
  auto t0 = std::chrono::steady_clock::now();
  Preset p = preset_by_name(opt.preset);
  if (opt.frames_per_drive > 0) p.frames_per_drive = opt.frames_per_drive;
  if (opt.test_per_split > 0) p.test_per_split = opt.test_per_split;
  if (opt.vistas_train > 0) p.vistas_train = opt.vistas_train;
  if (opt.out.empty()) throw UsageError("--out is required");
  Cameras cams;
  cams.rig = make_rig(p.scale, opt.seed);
  cams.mf.width = int(std::lround(640 * p.scale));
  cams.mf.height = int(std::lround(480 * p.scale));
  cams.mf.fx = cams.mf.fy = 0.85 * cams.mf.width;
  cams.mf.cx = (cams.mf.width - 1) / 2.0;
  cams.mf.cy = (cams.mf.height - 1) / 2.0;
  cams.left_rays = ray_table(cams.rig.left);
  cams.thermal_rays = ray_table(cams.rig.thermal);
  cams.mf_rays = ray_table(cams.mf);
  const Rig& rig = cams.rig;
  const int W = rig.left.width, H = rig.left.height;
  const fs::path out = opt.out;
  std::error_code ec;
  // A rerun replaces an earlier synth output completely (no stale frames of another preset);
  // any other non-empty folder is left alone.
  if (fs::is_directory(out) && !fs::is_empty(out)) {
    if (!fs::exists(out / "synth.json"))
      throw InputError(out.string() + ": folder is not empty and holds no synth.json (not a synth output); refusing to write there");
    for (const char* sub : {"freiburg", "freiburg_gt", "vistas", "mf"}) fs::remove_all(out / sub, ec);
  }
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError(out.string() + ": cannot create the output folder" + (ec ? ": " + ec.message() : ""));
  write_rig_json(out / "calibration.json", rig);
  write_camchain_yaml(out / "camchain.yaml", rig);

  SynthStats stats;
  std::vector<std::function<void()>> jobs;
  // Freiburg Thermal train layout; ground-truth labels in their own tree.
  for (int night = 0; night < 2; ++night)
    for (int k = 0; k < (night ? p.night_seqs : p.day_seqs); ++k)
      for (int j = 0; j < p.drives_per_seq; ++j) {
        int seq = night ? p.day_seqs + k : k;
        char seq_name[32];
        std::snprintf(seq_name, sizeof seq_name, "seq_%02d_%s/%02d", seq, night ? "night" : "day", j);
        fs::path rel = fs::path("train") / seq_name;
        uint64_t key = mix(mix(opt.seed, 100 + seq), j);
        auto drive = std::make_shared<Drive>(generate_drive(key, night, p.frames_per_drive));
        for (int f = 0; f < p.frames_per_drive; ++f) {
          (night ? stats.train_night : stats.train_day)++;
          jobs.push_back([=, &cams, &out] {
            FrameOut o = render(*drive, f, cams, true, true, mix(key, 1000 + f));
            std::string ts = stamp(key, f);
            fs::path dir = out / "freiburg" / rel, gt = out / "freiburg_gt" / rel;
            io::write_image(dir / "fl_rgb" / ("fl_rgb_" + ts + ".png"), rgb_image(W, H, o.left));
            io::write_image(dir / "fr_rgb" / ("fr_rgb_" + ts + ".png"), rgb_image(W, H, o.right));
            io::write_image(dir / "fl_ir" / ("fl_ir_" + ts + ".png"), grey16(rig.thermal.width, rig.thermal.height, o.raw));
            io::write_image(dir / "fl_ir_aligned" / ("fl_ir_aligned_" + ts + ".png"), grey16(W, H, o.aligned));
            io::write_npy(dir / "fl_depth" / ("fl_depth_" + ts + ".npy"), {H, W}, o.depth.data());
            io::write_image(gt / "fl_rgb_labels" / ("fl_rgb_labels_" + ts + ".png"), grey8(W, H, to_fr13(o.vistas)));
          });
        }
      }
  // Test layout: one frame per short drive; labels as int64 .npy with 13 on class borders.
  for (int night = 0; night < 2; ++night)
    for (int i = 0; i < p.test_per_split; ++i) {
      (night ? stats.test_night : stats.test_day)++;
      jobs.push_back([=, &cams, &out] {
        uint64_t key = mix(mix(opt.seed, 200 + night), i);
        Drive d = generate_drive(key, night, 8);
        FrameOut o = render(d, int(key % 6), cams, false, true, mix(key, 7));
        std::string ts = "fl_ir_aligned_" + stamp(key, 0);
        fs::path dir = out / "freiburg" / "test" / (night ? "night" : "day");
        io::write_image(dir / "ImagesRGB" / (ts + "_rgb.png"), rgb_image(W, H, o.left));
        io::write_image(dir / "ImagesIR" / (ts + "_ir.png"), grey16(W, H, o.aligned));
        auto lab = to_fr13(o.vistas);
        std::vector<int64_t> ids(lab.size());
        for (int y = 0; y < H; ++y)
          for (int x = 0; x < W; ++x) {
            size_t q = size_t(y) * W + x;
            bool border = (x + 1 < W && lab[q + 1] != lab[q]) || (y + 1 < H && lab[q + W] != lab[q]);
            ids[q] = border ? data::kIgnore : lab[q];
          }
        io::write_npy(dir / "SegmentationClass" / (ts + "_rgb.npy"), {H, W}, ids.data());
      });
    }
  // A labelled day RGB set in the Vistas v1.2 layout (JPEG images, Vistas ids).
  for (int i = 0; i < p.vistas_train + p.vistas_val; ++i) {
    stats.vistas++;
    jobs.push_back([=, &cams, &out] {
      uint64_t key = mix(mix(opt.seed, 300), i);
      Drive d = generate_drive(key, false, 8);
      FrameOut o = render(d, int(key % 6), cams, false, false, mix(key, 7));
      char name[32];
      std::snprintf(name, sizeof name, "synth%06d", i);
      fs::path split = out / "vistas" / (i < p.vistas_train ? "training" : "validation");
      io::write_image(split / "images" / (std::string(name) + ".jpg"), rgb_image(W, H, o.left));
      io::write_image(split / "v1.2" / "labels" / (std::string(name) + ".png"), grey8(W, H, o.vistas));
    });
  }
  // MF layout: 4-channel R,G,B,T (thermal 8-bit) from one co-located camera, MF label ids.
  for (int i = 0; i < 2 * p.mf_per_split; ++i) {
    stats.mf++;
    jobs.push_back([=, &cams, &out] {
      bool night = i % 2;
      uint64_t key = mix(mix(opt.seed, 400), i);
      Drive d = generate_drive(key, night, 8);
      View v = left_view(d, int(key % 6), cams);
      v.cam = &cams.mf;
      v.rays = &cams.mf_rays;
      auto prims = prims_at(d, 0, v.pos.z);
      std::vector<Surface> s;
      raycast(v, prims, s);
      auto rgb = shade_rgb(d, prims, v, s, mix(key, 1));
      auto raw = thermal_counts(temperatures(d, prims, v, s), cams.mf.width, cams.mf.height, d.seed, mix(key, 3));
      auto lab = vistas_labels(d, prims, s);
      int w = cams.mf.width, h = cams.mf.height;
      io::Image rgbt = io::Image::make(w, h, 4, 8);
      io::Image mfl = io::Image::make(w, h, 1, 8);
      for (size_t q = 0; q < size_t(w) * h; ++q) {
        for (int c = 0; c < 3; ++c) rgbt.u8[q * 4 + c] = rgb[q * 3 + c];
        double t = (raw[q] - 21800.0) / (25000.0 - 21800.0);
        rgbt.u8[q * 4 + 3] = uint8_t(std::clamp(std::lround(t * 255), 0l, 255l));
        // MF labels guard rails (6) although the 13 classes fold them into fence.
        mfl.u8[q] = lab[q] == vid::kGuardRail ? 6 : data::fr13_to_mf(data::vistas_to_fr13(lab[q]));
      }
      char name[16];
      std::snprintf(name, sizeof name, "%05d%c", i + 1, night ? 'N' : 'D');
      io::write_image(out / "mf" / "images" / (std::string(name) + ".png"), rgbt);
      io::write_image(out / "mf" / "labels" / (std::string(name) + ".png"), mfl);
    });
  }
  // MF split lists: half train, a quarter each val and test (day and night interleaved).
  {
    std::string train, val, test, test_day, test_night;
    for (int i = 0; i < 2 * p.mf_per_split; ++i) {
      char name[16];
      bool night = i % 2;
      std::snprintf(name, sizeof name, "%05d%c\n", i + 1, night ? 'N' : 'D');
      int part = (i / 2) % 4;
      if (part < 2) train += name;
      else if (part == 2) val += name;
      else (test += name, (night ? test_night : test_day) += name);
    }
    io::write_atomic(out / "mf" / "train.txt", train);
    io::write_atomic(out / "mf" / "val.txt", val);
    io::write_atomic(out / "mf" / "test.txt", test);
    io::write_atomic(out / "mf" / "test_day.txt", test_day);
    io::write_atomic(out / "mf" / "test_night.txt", test_night);
  }

  int threads = opt.threads > 0 ? opt.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t i; (i = next++) < jobs.size();) {
      try {
        jobs[i]();
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = jobs.size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  nlohmann::json manifest = {{"preset", p.name}, {"seed", opt.seed}, {"rgb_size", {W, H}},
                             {"thermal_size", {rig.thermal.width, rig.thermal.height}},
                             {"mf_size", {cams.mf.width, cams.mf.height}},
                             {"counts", {{"train_day", stats.train_day}, {"train_night", stats.train_night},
                                         {"test_day", stats.test_day}, {"test_night", stats.test_night},
                                         {"vistas", stats.vistas}, {"mf", stats.mf}}},
                             {"thermal_counts", {{"at_0C", kCountsAt0C}, {"per_degree_C", kCountsPerDegree}}},
                             {"depth", "fl_depth/*.npy: float32 metres, z in the fl_rgb frame, 0 = sky (no return)"}};
  io::write_atomic(out / "synth.json", manifest.dump(2) + "\n");
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace heatnet::synth
