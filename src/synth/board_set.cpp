// `heatnet synth-board`: a folder of circle-board images for the target-based calibration
// (synth/board.hpp), in the drive layout the calibrators read.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "heatnet/error.hpp"
#include "heatnet/io/atomic_file.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/synth/board.hpp"
#include "heatnet/synth/synth.hpp"
#include "synth/random.hpp"

namespace heatnet::synth {

namespace fs = std::filesystem;

namespace {

// The thermal camera's pixel pitch (the authors' FLIR ADK: 17 um) for the RIG.json guess.
constexpr double kPixelPitchMm = 0.017;

io::Image image_of(int w, int h, int channels, std::vector<uint8_t> px) {
  io::Image im;
  im.width = w;
  im.height = h;
  im.channels = channels;
  im.u8 = std::move(px);
  return im;
}

}  // namespace

BoardSetStats run_synth_board(const BoardSetOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out.empty()) throw UsageError("--out is required");
  if (o.boards < 1) throw UsageError("--boards must be positive");
  const Rig rig = o.world.empty() ? make_rig(preset_by_name(o.preset).scale, o.seed) : read_rig_json(o.world / "calibration.json");
  const BoardSpec& spec = o.spec;
  if (!(spec.spacing > 0)) throw UsageError("--spacing must be positive");
  const fs::path out = o.out;
  std::error_code ec;
  if (fs::is_directory(out) && !fs::is_empty(out)) {
    if (!fs::exists(out / "board.json"))
      throw InputError(out.string() + ": folder is not empty and holds no board.json (not a synth-board output); refusing to write there");
    for (const char* sub : {"fl_rgb", "fr_rgb", "fl_ir"}) fs::remove_all(out / sub, ec);
  }
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw InputError(out.string() + ": cannot create the output folder");

  const std::vector<BoardPose> poses = board_poses(rig, spec, o.boards, o.seed);
  const BoardRenderer renderer(rig, spec, o.supersample, mix(o.seed, 0xf9));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (size_t i; (i = next++) < poses.size();) {
      try {
        const BoardImages im = renderer.render(poses[i].cam_from_board, mix(o.seed, 5000 + i));
        char stem[32];
        std::snprintf(stem, sizeof stem, "board_%03zu.png", i);
        io::write_image(out / "fl_rgb" / ("fl_rgb_" + std::string(stem)), image_of(rig.left.width, rig.left.height, 3, im.left));
        io::write_image(out / "fr_rgb" / ("fr_rgb_" + std::string(stem)), image_of(rig.right.width, rig.right.height, 3, im.right));
        io::Image t = io::Image::make(rig.thermal.width, rig.thermal.height, 1, 16);
        t.u16 = im.thermal;
        io::write_image(out / "fl_ir" / ("fl_ir_" + std::string(stem)), t);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = poses.size();
      }
    }
  };
  const int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  BoardSetStats stats;
  nlohmann::json pose_list = nlohmann::json::array();
  for (size_t i = 0; i < poses.size(); ++i) {
    (poses[i].view == BoardView::Both ? stats.both : stats.thermal_only)++;
    const Pose& p = poses[i].cam_from_board;
    nlohmann::json m = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) m.push_back({p.R[0][r], p.R[1][r], p.R[2][r], p.t[r]});
    m.push_back({0, 0, 0, 1});
    char stem[32];
    std::snprintf(stem, sizeof stem, "board_%03zu", i);
    pose_list.push_back({{"key", stem}, {"view", poses[i].view == BoardView::Both ? "both" : "thermal_only"}, {"T_fl_rgb_board", m}});
  }
  // The calibrators' RIG.json; the thermal guess is the nominal focal length (truth rounded to
  // 0.1 mm) and the image centre, as a lens data sheet would give.
  const double focal_mm = std::round(rig.thermal.fx * kPixelPitchMm * 10) / 10;
  const nlohmann::json rig_file = {{"K_rgb", {{rig.left.fx, 0, rig.left.cx}, {0, rig.left.fy, rig.left.cy}, {0, 0, 1}}},
                                   {"baseline_m", rig.baseline()},
                                   {"width", rig.thermal.width},
                                   {"height", rig.thermal.height},
                                   {"focal_mm", focal_mm},
                                   {"pixel_pitch_mm", kPixelPitchMm}};
  io::write_atomic(out / "rig.json", rig_file.dump(2) + "\n");
  write_rig_json(out / "calibration.json", rig);
  write_camchain_yaml(out / "camchain.yaml", rig);
  const nlohmann::json board = {{"grid", {{"cols", spec.cols}, {"rows", spec.rows}, {"layout", "opencv asymmetric: ((2 j + i % 2) s, i s)"}}},
                                {"spacing_m", spec.spacing},
                                {"diameter_m", spec.diam()},
                                {"margin_m", spec.border()},
                                {"supersample", o.supersample},
                                {"seed", o.seed},
                                {"temperatures_C", {{"background", 12}, {"board", 20}, {"circles", 42}}},
                                {"poses", pose_list}};
  io::write_atomic(out / "board.json", board.dump(2) + "\n");
  stats.spacing = spec.spacing;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace heatnet::synth
