#include "detection_samples_stage.hpp"

#include <cmath>
#include <set>
#include <sstream>

namespace visionpipe::sim {

namespace {

// A list of names, each one of `allowed`, no repeats, not empty.
ValueCheck names_among(std::vector<std::string> allowed) {
  std::string doc = "each one of";
  for (size_t i = 0; i < allowed.size(); ++i) doc += (i ? ", " : " ") + allowed[i];
  return {doc, [allowed, doc](const ParamValue& v) -> std::string {
            const auto* list = std::get_if<std::vector<std::string>>(&v);
            if (!list) return {};
            if (list->empty()) return "must not be empty (" + doc + ")";
            std::set<std::string> seen;
            for (const std::string& name : *list) {
              if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
                return "'" + name + "' is not allowed (" + doc + ")";
              if (!seen.insert(name).second) return "'" + name + "' is listed twice";
            }
            return {};
          }};
}

// Frame timestamps: a nominal 25 frames per second.
constexpr std::int64_t kFramePeriodNs = 40'000'000;

}  // namespace

void DetectionSamplesStage::Params::declare(ParamBinder<Params>& b) {
  b.field("kind", &Params::kind, "crops: one labelled crop per frame; frames: full frames with robot boxes")
      .choices({"crops", "frames"});
  b.field("count", &Params::count, "frames emitted, then end of stream").range(1, 1e7);
  b.field("seed", &Params::seed, "with the frame index the only source of randomness (1 = train, 2 = test, ...)")
      .range(0, 2147483647);
  b.field("size", &Params::size, "crop side (kind crops)").range(16, 512).unit("px");
  b.field("width", &Params::width, "frame width (kind frames)").range(64, 4096).unit("px");
  b.field("height", &Params::height, "frame height (kind frames)").range(64, 4096).unit("px");
  b.field("positive_fraction", &Params::positive_fraction,
          "kind crops: fraction of crops showing a robot, exact in every block of 20 frames (shuffled in it)")
      .range(0.0, 1.0);
  b.field("water", &Params::water, "water conditions, drawn uniformly per sample")
      .check(names_among({"clear", "stained", "hazy"}));
  b.field("negatives", &Params::negatives,
          "negative kinds, drawn uniformly per negative crop (frames: distractor kinds, background ignored)")
      .check(names_among({"stone", "coral", "fish", "background"}));
  b.field("max_targets", &Params::max_targets, "kind frames: robots per frame, uniform in 0..max_targets").range(0, 16);
  b.field("max_distractors", &Params::max_distractors,
          "kind frames: stones/corals/fish per frame, uniform in 0..max_distractors")
      .range(0, 32);
  b.field("distance_m", &Params::distance_m, "[nearest, farthest] object distance")
      .range(0.05, 20.0).unit("m").check(checks::list_size(2));
  b.field("samples", &Params::samples, "supersampling grid per axis (anti-aliasing)").range(1, 4);
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.distance_m.size() == 2 && p.distance_m[0] > p.distance_m[1])
      issues.push_back({"distance_m", "nearest must not exceed farthest, got [" + format_value(p.distance_m[0]) +
                                          ", " + format_value(p.distance_m[1]) + "]"});
  });
}

Contract DetectionSamplesStage::contract() {
  Contract c;
  c.output(kImage).output(kTruth);
  c.metric("frames_count", "count", MetricGoal::kNone, "samples emitted")
      .metric("positives_count", "count", MetricGoal::kNone, "positive crops (kind crops)")
      .metric("negatives_count", "count", MetricGoal::kNone, "negative crops (kind crops)")
      .metric("targets_count", "count", MetricGoal::kNone, "targets drawn (kind frames)")
      .metric("distractors_count", "count", MetricGoal::kNone, "distractors drawn (kind frames)")
      .metric("clear_count", "count", MetricGoal::kNone, "samples in clear water")
      .metric("stained_count", "count", MetricGoal::kNone, "samples in stained water")
      .metric("hazy_count", "count", MetricGoal::kNone, "samples in hazy water");
  return c;
}

detection::GeneratorConfig DetectionSamplesStage::config_of(const Params& p) {
  detection::GeneratorConfig c;
  c.frames = p.kind == "frames";
  c.crop_size = p.size;
  c.width = p.width;
  c.height = p.height;
  c.positive_fraction = p.positive_fraction;
  c.waters.clear();
  for (const std::string& w : p.water) c.waters.push_back(detection::water_from_name(w));
  c.negatives.clear();
  for (const std::string& n : p.negatives) c.negatives.push_back(detection::negative_from_name(n));
  c.max_targets = p.max_targets;
  c.max_distractors = p.max_distractors;
  if (p.distance_m.size() != 2) VP_THROW("distance_m must have 2 elements, got " << p.distance_m.size());
  c.min_distance_m = p.distance_m[0];
  c.max_distance_m = p.distance_m[1];
  c.samples = p.samples;
  c.seed = static_cast<std::uint64_t>(p.seed);
  return c;
}

void DetectionSamplesStage::open(const OpenContext& ctx) {
  generator_ = std::make_unique<detection::DetectionSampleGenerator>(config_of(params_));
  std::ostringstream os;
  os << params_.count << " " << params_.kind << " (seed " << params_.seed << ", ";
  if (params_.kind == "crops")
    os << params_.size << "x" << params_.size << " px, positive fraction " << params_.positive_fraction << ")";
  else
    os << params_.width << "x" << params_.height << " px, up to " << params_.max_targets << " robots and "
       << params_.max_distractors << " distractors)";
  ctx.log(LogLevel::kInfo, os.str());
}

void DetectionSamplesStage::process(ProcessContext& ctx) {
  if (next_frame_ >= params_.count) {
    ctx.end_of_stream();
    return;
  }
  const int frame = next_frame_++;
  ctx.set_timestamp_ns(frame * kFramePeriodNs);
  detection::RenderedSample sample = generator_->render(static_cast<std::uint64_t>(frame));

  Detections truth;
  truth.camera = std::string(kCamera);
  truth.image_size = sample.image.size();
  if (!generator_->config().frames) {
    if (sample.positive) {
      truth.items.push_back({cv::Rect2d(0, 0, sample.image.cols, sample.image.rows), 1.0, 0, std::string(kLabel)});
      ++positives_;
    } else {
      ++negatives_;
    }
  } else {
    for (const detection::SampleObject& o : sample.objects) {
      if (o.kind != detection::ObjectKind::kRobot) {
        ++distractors_;
        continue;
      }
      if (!o.visible) continue;
      truth.items.push_back({cv::Rect2d(o.box), 1.0, 0, std::string(kLabel)});
      ++targets_;
    }
  }
  ++per_water_[static_cast<int>(sample.water)];
  ctx.put(kImage, Image{std::move(sample.image), std::string(kCamera)});
  ctx.put(kTruth, std::move(truth));
}

Metrics DetectionSamplesStage::metrics() const {
  Metrics m;
  m.values["frames_count"] = next_frame_;
  if (params_.kind == "crops") {
    m.values["positives_count"] = positives_;
    m.values["negatives_count"] = negatives_;
  } else {
    m.values["targets_count"] = targets_;
    m.values["distractors_count"] = distractors_;
  }
  m.values["clear_count"] = per_water_[0];
  m.values["stained_count"] = per_water_[1];
  m.values["hazy_count"] = per_water_[2];
  return m;
}

}  // namespace visionpipe::sim
