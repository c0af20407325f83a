#include "heatnet/train/pseudo_label.hpp"

#include <chrono>

#include <opencv2/imgproc.hpp>

#include "frames.hpp"
#include "heatnet/error.hpp"
#include "heatnet/io/image.hpp"
#include "heatnet/train/model_io.hpp"
#include "run_folder.hpp"

namespace heatnet::train {
namespace fs = std::filesystem;

PseudoLabelStats pseudo_label(const PseudoLabelOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!fs::is_directory(o.train_root)) throw InputError(o.train_root.string() + ": folder not found (--data)");
  if (o.out.empty()) throw UsageError("no output folder (--out)");
  LoadedModel model = load_model(o.checkpoint);
  std::vector<data::FreiburgSample> samples;
  for (auto& s : data::list_freiburg_train(o.train_root))
    if (o.night || !s.night) samples.push_back(std::move(s));
  if (samples.empty()) throw InputError(o.train_root.string() + ": no frames to label");
  DataSpec spec;
  spec.scale = o.scale;
  data::PreprocessConfig pre = preprocess_for(spec);
  pre.test_columns = {0, 0, pre.resize_width, pre.resize_height};  // the whole resized frame
  ProgressBar bar("pseudo-label", 0, int64_t(samples.size()), o.progress);
  for (size_t i = 0; i < samples.size(); i += size_t(o.batch)) {
    size_t j = std::min(samples.size(), i + size_t(o.batch));
    std::vector<data::RgbtFrame> raw;
    std::vector<float> rgb, thermal;
    for (size_t k = i; k < j; ++k) {
      raw.push_back(data::load_freiburg(samples[k]));
      data::Prepared p = data::prepare_test(raw.back(), pre);
      rgb.insert(rgb.end(), p.rgb.begin(), p.rgb.end());
      thermal.insert(thermal.end(), p.thermal.begin(), p.thermal.end());
    }
    const int64_t n = int64_t(j - i), h = pre.resize_height, w = pre.resize_width;
    nn::PredictOptions options;
    options.logits = false;
    nn::Prediction pred = predict(*model.net, model.spec.modality, Tensor::from<float>({n, 3, h, w}, rgb),
                                  Tensor::from<float>({n, 1, h, w}, thermal), options);
    const auto& labels = pred.labels;
    auto& conf = pred.confidence;
    for (int64_t k = 0; k < n; ++k) {
      const auto& s = samples[i + size_t(k)];
      const int W = raw[size_t(k)].rgb.width, H = raw[size_t(k)].rgb.height;
      cv::Mat small(int(h), int(w), CV_8UC1), full;
      for (int64_t q = 0; q < h * w; ++q) small.data[q] = uint8_t(labels[size_t(k * h * w + q)]);
      cv::resize(small, full, {W, H}, 0, 0, cv::INTER_NEAREST);
      io::Image out = io::Image::make(W, H, 1, 8);
      std::copy(full.data, full.data + size_t(W) * H, out.u8.begin());
      const fs::path dir = o.out / s.sequence;
      io::write_image(dir / o.folder / (o.folder + "_" + s.stamp + ".png"), out);
      if (o.confidence) {
        cv::Mat cs(int(h), int(w), CV_32FC1, conf.data() + k * h * w), cf;
        cv::resize(cs, cf, {W, H}, 0, 0, cv::INTER_LINEAR);
        io::Image c16 = io::Image::make(W, H, 1, 16);
        for (int64_t q = 0; q < int64_t(W) * H; ++q)
          c16.u16[size_t(q)] = uint16_t(std::clamp(cf.at<float>(int(q)), 0.0f, 1.0f) * 65535.0f + 0.5f);
        io::write_image(dir / (o.folder + "_confidence") / (o.folder + "_confidence_" + s.stamp + ".png"), c16);
      }
    }
    bar.update(int64_t(j), "");
  }
  bar.finish();
  PseudoLabelStats st;
  st.frames = int(samples.size());
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace heatnet::train
