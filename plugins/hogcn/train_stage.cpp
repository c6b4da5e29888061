#include "train_stage.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "detector.hpp"
#include "feature_params.hpp"

namespace visionpipe::hogcn {

namespace {

// A window covering a truth box by less than this IoU is background (the VOC criterion is 0.5; a
// margin below it keeps shifted views of the object out of the negatives).
constexpr double kBackgroundIou = 0.3;
// A random background window may lie on truth boxes by at most this fraction of its area.
constexpr double kMaxRandomOverlap = 0.2;
constexpr int kRandomAttempts = 50;
// Largest random background window, as a fraction of the image's shorter side.
constexpr double kMaxRandomSide = 0.75;

}  // namespace

void train_linear_svm(const TrainingSet& set, int descriptor_length, double c, std::vector<float>& weights,
                      double& bias, double& accuracy_pct) {
  const int rows = static_cast<int>(set.size());
  VP_CHECK(rows > 0 && set.descriptors.size() == static_cast<size_t>(rows) * descriptor_length,
           "the training set is empty or malformed");
  const cv::Mat samples(rows, descriptor_length, CV_32F, const_cast<float*>(set.descriptors.data()));
  const cv::Mat labels(rows, 1, CV_32S, const_cast<int*>(set.labels.data()));
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::LINEAR);
  svm->setC(c);
  svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-6));
  try {
    svm->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels));
  } catch (const cv::Exception& e) {
    VP_THROW("cv::ml::SVM training failed on " << rows << " samples: " << e.err);
  }
  // A linear SVM keeps one compressed support vector: decision = alpha * sv . x - rho.
  const cv::Mat sv = svm->getSupportVectors();
  cv::Mat alpha, sv_index;
  const double rho = svm->getDecisionFunction(0, alpha, sv_index);
  VP_CHECK(sv.rows == 1 && sv.cols == descriptor_length && alpha.total() == 1,
           "cv::ml::SVM returned " << sv.rows << " support vectors of " << sv.cols << " values, expected one of "
                                   << descriptor_length);
  const double a = alpha.type() == CV_64F ? alpha.at<double>(0) : alpha.at<float>(0);
  weights.resize(static_cast<size_t>(descriptor_length));
  for (int k = 0; k < descriptor_length; ++k) weights[k] = static_cast<float>(a * sv.at<float>(0, k));
  bias = -rho;
  // OpenCV's sign convention depends on the order it saw the classes in: orient the collapsed
  // model so that a positive score agrees with OpenCV's own prediction of label +1.
  cv::Mat predicted;
  svm->predict(samples, predicted);
  std::vector<double> scores(static_cast<size_t>(rows));
  int agree = 0;
  for (int i = 0; i < rows; ++i) {
    double s = bias;
    const float* x = samples.ptr<float>(i);
    for (int k = 0; k < descriptor_length; ++k) s += static_cast<double>(weights[k]) * x[k];
    scores[static_cast<size_t>(i)] = s;
    if ((s > 0) == (predicted.at<float>(i) > 0)) ++agree;
  }
  const bool flip = agree * 2 < rows;
  if (flip) {
    for (float& w : weights) w = -w;
    bias = -bias;
  }
  // Negating every weight and the bias negates every score exactly: no second pass over the set.
  int correct = 0;
  for (int i = 0; i < rows; ++i) {
    const double s = flip ? -scores[static_cast<size_t>(i)] : scores[static_cast<size_t>(i)];
    if ((s > 0) == (set.labels[i] > 0)) ++correct;
  }
  accuracy_pct = 100.0 * correct / rows;
}

void TrainStage::Params::declare(ParamBinder<Params>& b) {
  b.field("model", &Params::model, "model file written at the end of the run (atomically)").output_path().required();
  declare_feature_params(b);
  b.field("C", &Params::C, "soft-margin cost of the linear SVM: larger = fewer training errors, narrower margin")
      .range(1e-6, 1e6);
  b.field("flip_positives", &Params::flip_positives, "also train on every positive mirrored left-right");
  b.field("random_negatives_per_frame", &Params::random_negatives_per_frame,
          "random background windows (off the truth boxes) taken as negatives from every frame")
      .range(0, 1000);
  b.field("seed", &Params::seed, "seed of the random background windows").range(0, 2147483647);
  b.field("min_positive_px", &Params::min_positive_px, "smallest truth box side (inside the image) made a positive")
      .range(1, 10000).unit("px");
  b.field("small_positives", &Params::small_positives,
          "a truth box under min_positive_px: error, or skip (no positive; kept off the negatives, e.g. a box the "
          "image border cuts to a sliver)")
      .choices({"error", "skip"});
  b.field("label_name", &Params::label_name, "class name stored in the model; empty = the truth boxes' label_name");
  b.field("mining_rounds", &Params::mining_rounds,
          "hard-negative mining rounds: rescan the stored frames, add false positives, retrain")
      .range(0, 10);
  b.field("mining_threshold", &Params::mining_threshold, "score from which a background window is a false positive")
      .range(-10.0, 10.0);
  b.field("mining_max_per_frame", &Params::mining_max_per_frame, "hard negatives added per frame and round")
      .range(1, 1000);
  b.field("mining_min_object_px", &Params::mining_min_object_px, "smallest window the mining scan tries")
      .range(8.0, 10000.0).unit("px");
  b.field("mining_scale_step", &Params::mining_scale_step, "pyramid step of the mining scan").range(1.01, 4.0);
  b.field("max_stored_frames", &Params::max_stored_frames, "frames kept in memory for hard-negative mining")
      .range(1, 100000);
}

void TrainStage::open(const OpenContext& ctx) {
  refuse_run_report_path(params_.model, ctx.output_dir());
  options_ = feature_options_of(params_);
  table_ = table_for(options_, params_.color_names_table, owned_table_);
  extractor_.emplace(options_, table_);
  random_.seed(static_cast<std::mt19937::result_type>(params_.seed));
}

void TrainStage::process(ProcessContext& ctx) {
  // The run is stopping (a failure elsewhere, Ctrl-C): the samples are incomplete, so close()
  // must not write a model from them. (close() itself is not told why it is called.)
  if (ctx.stop_requested()) failed_ = true;
  try {
    const Image& image = ctx.require(kImage);
    const Detections& truth = ctx.require(kTruth);
    const cv::Mat& m = image.mat;
    if (m.empty() || m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3 && m.channels() != 4))
      VP_THROW("frame " << ctx.frame_index() << ": training needs a non-empty 8-bit BGR image, got " << m.cols << "x"
                        << m.rows << " " << cv::typeToString(m.type()));
    ++frames_;
    const cv::Rect2d whole(0, 0, m.cols, m.rows);
    std::vector<cv::Rect2d> boxes;      // every truth box: negatives and mining keep off them
    std::vector<cv::Rect2d> positives;  // those large enough to train on
    for (const Detection& d : truth.items) {
      const cv::Rect2d box = d.box & whole;
      const bool small = box.width < params_.min_positive_px || box.height < params_.min_positive_px;
      if (small && params_.small_positives == "error")
        VP_THROW("frame " << ctx.frame_index() << " (camera '" << image.camera << "'): truth box " << d.box
                          << " is, inside the " << m.cols << "x" << m.rows << " image, smaller than min_positive_px "
                          << params_.min_positive_px << " (small_positives: skip leaves such boxes out)");
      if (box.area() > 0) boxes.push_back(box);
      if (small) {
        ++small_skipped_;
        continue;
      }
      positives.push_back(box);
      if (truth_label_.empty()) truth_label_ = d.label_name;
    }
    if (boxes.empty()) {
      set_.add(extractor_->crop_descriptor(m), -1);
      ++negatives_;
    }
    cv::Mat mirrored;
    if (params_.flip_positives && !positives.empty()) cv::flip(m, mirrored, 1);
    for (const cv::Rect2d& box : positives) {
      // A box that is the whole image is a crop: the same descriptor as whole_image detection.
      const bool is_crop = box.area() >= whole.area() * (1 - 1e-9);
      set_.add(is_crop ? extractor_->crop_descriptor(m) : extractor_->box_descriptor(m, box), 1);
      ++positives_;
      if (params_.flip_positives) {
        const cv::Rect2d flipped(m.cols - box.x - box.width, box.y, box.width, box.height);
        set_.add(is_crop ? extractor_->crop_descriptor(mirrored) : extractor_->box_descriptor(mirrored, flipped), 1);
        ++positives_;
      }
    }
    add_random_negatives(m, boxes);
    if (params_.mining_rounds > 0 && stored_.size() < static_cast<size_t>(params_.max_stored_frames))
      stored_.push_back({m, boxes});  // shares the packet's pixels (packets are immutable)
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void TrainStage::add_random_negatives(const cv::Mat& image, const std::vector<cv::Rect2d>& boxes) {
  // Up to 3/4 of the shorter side: a window the size of the whole image would repeat the image's
  // own sample (a negative crop) instead of showing a part of the background.
  const double largest = kMaxRandomSide * std::min(image.cols, image.rows);
  if (params_.random_negatives_per_frame == 0 || largest < options_.window_px) return;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int added = 0, attempt = 0; added < params_.random_negatives_per_frame && attempt < kRandomAttempts;
       ++attempt) {
    // Log-uniform size between one window and `largest`.
    const double side = options_.window_px * std::pow(largest / options_.window_px, unit(random_));
    // Two statements: the order of a call's arguments is unspecified (gcc draws the second first,
    // clang the first), and one seed must give the same negatives under every compiler.
    const double y = unit(random_) * (image.rows - side);
    const cv::Rect2d window(unit(random_) * (image.cols - side), y, side, side);
    double covered = 0;
    for (const cv::Rect2d& b : boxes) covered += (window & b).area();
    if (covered > kMaxRandomOverlap * window.area()) continue;
    set_.add(extractor_->box_descriptor(image, window), -1);
    ++negatives_;
    ++added;
  }
}

void TrainStage::train_and_mine() {
  const int length = options_.descriptor_length();
  LinearModel model;
  model.options = options_;
  model.color_names_source = table_source(table_);
  model.label_name = !params_.label_name.empty() ? params_.label_name
                     : !truth_label_.empty()     ? truth_label_
                                                 : "object";
  train_linear_svm(set_, length, params_.C, model.weights, model.bias, accuracy_pct_);
  ScanOptions scan;
  scan.min_object_px = params_.mining_min_object_px;
  scan.scale_step = params_.mining_scale_step;
  scan.threshold = params_.mining_threshold;
  scan.max_detections = params_.mining_max_per_frame;
  for (int round = 0; round < params_.mining_rounds; ++round) {
    SlidingWindowDetector detector(model, table_);
    std::uint64_t added = 0;
    std::vector<CellGrid> level_grids;  // the scan's cells, reused for the mined descriptors
    for (const StoredFrame& frame : stored_) {
      if (frame.image.cols < scan.min_object_px || frame.image.rows < scan.min_object_px) continue;
      std::vector<ScoredWindow> false_positives;
      for (const ScoredWindow& w : detector.detect(frame.image, scan, &level_grids)) {
        const bool on_object = std::any_of(frame.boxes.begin(), frame.boxes.end(), [&](const cv::Rect2d& b) {
          return intersection_over_union(b, w.box) >= kBackgroundIou;
        });
        if (!on_object) false_positives.push_back(w);
      }
      // The descriptors exactly as the scan scored them (not resampled around the box: on small
      // windows a sub-pixel shift changes the HOG enough to miss the window the detector sees).
      for (const auto& d : detector.descriptors_of(level_grids, false_positives)) set_.add(d, -1);
      added += false_positives.size();
    }
    ++rounds_done_;
    hard_negatives_ += added;
    if (added == 0) break;  // the model has no false positive left on the stored frames
    train_linear_svm(set_, length, params_.C, model.weights, model.bias, accuracy_pct_);
  }
  model.training = {{"C", params_.C},
                    {"positives", static_cast<double>(positives_)},
                    {"negatives", static_cast<double>(negatives_)},
                    {"hard_negatives", static_cast<double>(hard_negatives_)},
                    {"mining_rounds", static_cast<double>(rounds_done_)},
                    {"frames", static_cast<double>(frames_)},
                    {"training_accuracy_pct", accuracy_pct_}};
  model.save(params_.model);
}

void TrainStage::close() {
  if (failed_ || !extractor_) return;  // a failed or stopped run leaves no model behind
  if (positives_ == 0 || negatives_ == 0)
    VP_THROW("cannot train '" << params_.model << "': " << positives_ << " positive and " << negatives_
                              << " negative samples from " << frames_
                              << " frames; both classes are needed (an empty training folder or one without "
                              << (positives_ == 0 ? "truth boxes" : "negative images") << "?); no model written");
  train_and_mine();
}

Metrics TrainStage::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"positives_count", static_cast<double>(positives_)},
           {"small_positives_skipped_count", static_cast<double>(small_skipped_)},
           {"negatives_count", static_cast<double>(negatives_)},
           {"hard_negatives_count", static_cast<double>(hard_negatives_)},
           {"mining_rounds_count", static_cast<double>(rounds_done_)},
           {"descriptor_length", static_cast<double>(options_.descriptor_length())},
           {"training_accuracy_pct", accuracy_pct_}}};
}

}  // namespace visionpipe::hogcn
