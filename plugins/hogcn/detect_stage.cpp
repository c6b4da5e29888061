#include "detect_stage.hpp"

#include "feature_params.hpp"

namespace visionpipe::hogcn {

void DetectStage::Params::declare(ParamBinder<Params>& b) {
  // Written by a training run, which may come after this pipeline is validated.
  b.field("model", &Params::model, "model file written by hogcn.train_svm (may not exist yet at validate time)")
      .path()
      .may_not_exist()
      .required();
  declare_feature_params(b);
  b.field("mode", &Params::mode,
          "sliding: pyramid scan + NMS; whole_image: the image resized to the window is one sample (crops)")
      .choices({"sliding", "whole_image"});
  b.field("stride_cells", &Params::stride_cells, "step between windows, in cells").range(1, 16);
  b.field("scale_step", &Params::scale_step, "size ratio of consecutive pyramid levels").range(1.01, 4.0);
  b.field("min_object_px", &Params::min_object_px, "smallest object searched (first pyramid level)")
      .range(8.0, 10000.0).unit("px");
  b.field("max_object_px", &Params::max_object_px, "largest object searched; 0 = up to the whole image")
      .range(0.0, 1e5).unit("px");
  b.field("score_threshold", &Params::score_threshold, "smallest SVM score reported (0 = the decision boundary)")
      .range(-100.0, 100.0).deprecated_alias("threshold");
  b.field("nms_threshold", &Params::nms_threshold, "IoU above which the weaker of two windows is dropped")
      .range(0.0, 1.0).deprecated_alias("nms_overlap");
  b.field("max_detections", &Params::max_detections, "strongest detections kept per image").range(1, 10000);
  // A one-class model knows no index; the pipeline says which truth label (e.g. a scene's object
  // index, which depth.at_detections makes the point's id) its detections are.
  b.field("label", &Params::label, "class index given to every detection (Detection::label)").min(0);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.max_object_px > 0 && p.max_object_px < p.min_object_px)
      issues.push_back({"max_object_px", "must be 0 (no limit) or at least min_object_px (" +
                                             format_value(p.min_object_px) + "), got " +
                                             format_value(p.max_object_px)});
  });
}

void DetectStage::open(const OpenContext& /*ctx*/) {
  const FeatureOptions options = feature_options_of(params_);
  const ColorNamesTable* table = table_for(options, params_.color_names_table, owned_table_);
  model_ = LinearModel::load(params_.model);
  model_.check_matches(options, table_source(table), params_.model);
  detector_.emplace(model_, table);
  scan_.stride_cells = params_.stride_cells;
  scan_.scale_step = params_.scale_step;
  scan_.min_object_px = params_.min_object_px;
  scan_.max_object_px = params_.max_object_px;
  scan_.threshold = params_.score_threshold;
  scan_.nms_overlap = params_.nms_threshold;
  scan_.max_detections = params_.max_detections;
}

void DetectStage::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  const cv::Mat& m = image.mat;
  if (m.empty() || m.depth() != CV_8U || (m.channels() != 1 && m.channels() != 3 && m.channels() != 4))
    VP_THROW("frame " << ctx.frame_index() << ": the HOG-CN detector needs a non-empty 8-bit BGR image, got "
                      << m.cols << "x" << m.rows << " " << cv::typeToString(m.type()));
  ++frames_;
  Detections out;
  out.camera = image.camera;
  out.image_size = m.size();
  try {
    if (params_.mode == "whole_image") {
      if (m.cols < params_.cell_px || m.rows < params_.cell_px)
        VP_THROW("a " << m.cols << "x" << m.rows << " image is smaller than one " << params_.cell_px << " px cell");
      const double score = detector_->score_whole_image(m);
      if (score >= params_.score_threshold)
        out.items.push_back({cv::Rect2d(0, 0, m.cols, m.rows), score, params_.label, model_.label_name});
    } else {
      for (const ScoredWindow& w : detector_->detect(m, scan_))
        out.items.push_back({w.box, w.score, params_.label, model_.label_name});
    }
  } catch (const Error& e) {
    VP_THROW("frame " << ctx.frame_index() << " (camera '" << image.camera << "'): " << e.what());
  }
  detections_ += out.items.size();
  ctx.put(kDetections, std::move(out));
}

Metrics DetectStage::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"detections_count", static_cast<double>(detections_)},
           {"windows_scored_count", detector_ ? static_cast<double>(detector_->windows_scored()) : 0.0}}};
}

}  // namespace visionpipe::hogcn
