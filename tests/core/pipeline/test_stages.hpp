// Small stage contracts for the parser and validator tests, registered in-process.
//
// They mirror the shapes real pipelines have (sources, a two-input matcher with two interchangeable
// implementations, sinks) and cover every parameter type. process() is never called: these tests
// stop at validation.
#pragma once

#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "visionpipe/core/registry.hpp"

namespace visionpipe::test {

// A stage that never runs: validation only needs its contract.
class Inert : public Stage {
 public:
  void process(ProcessContext&) override {}
};

// test.camera: a source.  out image (image).
class Camera final : public Inert {
 public:
  static constexpr std::string_view kName = "test.camera";
  static constexpr std::string_view kSummary = "image source";
  static constexpr OutputPort<Image> kImage{"image", "frames"};
  struct Params {
    std::string pattern;
    bool color = false;
    double fps = 25.0;
    std::string mode = "gray";
    static void declare(ParamBinder<Params>& b) {
      b.field("pattern", &Params::pattern, "glob of the images").path();
      b.field("color", &Params::color, "read colour");
      b.field("fps", &Params::fps, "frame rate").range(0.5, 240).unit("Hz");
      b.field("mode", &Params::mode, "pixel format").choices({"gray", "color", "raw"});
    }
  };
  static Contract contract() { return Contract{}.output(kImage); }
  explicit Camera(const Params&) {}
};

// test.rectify: in left, right (image); out left, right (image).
class Rectify final : public Inert {
 public:
  static constexpr std::string_view kName = "test.rectify";
  static constexpr std::string_view kSummary = "stereo rectification";
  static constexpr InputPort<Image> kLeftIn{"left", "left image"};
  static constexpr InputPort<Image> kRightIn{"right", "right image"};
  static constexpr OutputPort<Image> kLeftOut{"left", "rectified left"};
  static constexpr OutputPort<Image> kRightOut{"right", "rectified right"};
  struct Params {
    std::string calibration;
    static void declare(ParamBinder<Params>& b) {
      b.field("calibration", &Params::calibration, "stereo calibration file").path().required();
    }
  };
  static Contract contract() { return Contract{}.input(kLeftIn).input(kRightIn).output(kLeftOut).output(kRightOut); }
  explicit Rectify(const Params&) {}
};

// stereo.bm and stereo.sgbm: in left, right (image); out disparity (disparity). Same ports, other
// parameters, so that swapping one for the other is a one-line change.
class StereoBm final : public Inert {
 public:
  static constexpr std::string_view kName = "stereo.bm";
  static constexpr std::string_view kSummary = "block matching";
  static constexpr InputPort<Image> kLeft{"left", "left image"};
  static constexpr InputPort<Image> kRight{"right", "right image"};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity map"};
  struct Params {
    int num_disparities = 64;
    int block_size = 15;
    static void declare(ParamBinder<Params>& b) {
      b.field("num_disparities", &Params::num_disparities, "search range")
          .range(16, 1024).unit("px").check(checks::multiple_of(16));
      b.field("block_size", &Params::block_size, "window side").range(5, 255).unit("px").check(checks::odd());
    }
  };
  static Contract contract() { return Contract{}.input(kLeft).input(kRight).output(kDisparity); }
  explicit StereoBm(const Params&) {}
};

class StereoSgbm final : public Inert {
 public:
  static constexpr std::string_view kName = "stereo.sgbm";
  static constexpr std::string_view kSummary = "semi-global matching";
  static constexpr InputPort<Image> kLeft{"left", "left image"};
  static constexpr InputPort<Image> kRight{"right", "right image"};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "disparity map"};
  struct Params {
    int num_disparities = 64;
    int block_size = 5;
    int p1 = 8;
    int p2 = 32;
    std::string mode = "sgbm";
    static void declare(ParamBinder<Params>& b) {
      b.field("num_disparities", &Params::num_disparities, "search range")
          .range(16, 1024).unit("px").check(checks::multiple_of(16));
      b.field("block_size", &Params::block_size, "window side").range(1, 11).unit("px").check(checks::odd());
      b.field("p1", &Params::p1, "small disparity change penalty").min(0);
      b.field("p2", &Params::p2, "large disparity change penalty").min(0);
      b.field("mode", &Params::mode, "variant").choices({"sgbm", "hh", "3way"});
      b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
        if (p.p2 <= p.p1)
          issues.push_back({"p2", "must be larger than p1 (" + std::to_string(p.p1) + "), got " + std::to_string(p.p2)});
      });
    }
  };
  static Contract contract() { return Contract{}.input(kLeft).input(kRight).output(kDisparity); }
  explicit StereoSgbm(const Params&) {}
};

// test.writer: in image (image, required), mask (image, optional). Every list type and an output
// path.
class Writer final : public Inert {
 public:
  static constexpr std::string_view kName = "test.writer";
  static constexpr std::string_view kSummary = "writes images";
  static constexpr InputPort<Image> kImage{"image", "what to write"};
  static constexpr InputPort<Image> kMask{"mask", "optional mask", false};
  struct Params {
    std::string path = "frames";
    std::vector<int> sizes{1, 2};
    std::vector<double> weights{0.5};
    std::vector<std::string> labels;
    std::vector<std::string> overlays;
    static void declare(ParamBinder<Params>& b) {
      b.field("path", &Params::path, "output folder").output_path();
      b.field("sizes", &Params::sizes, "sizes").range(1, 100);
      b.field("weights", &Params::weights, "weights").range(0, 1);
      b.field("labels", &Params::labels, "label names");
      b.field("overlays", &Params::overlays, "overlay images").path();
    }
  };
  static Contract contract() { return Contract{}.input(kImage).input(kMask); }
  explicit Writer(const Params&) {}
};

// test.recorder: in anything (any).
class Recorder final : public Inert {
 public:
  static constexpr std::string_view kName = "test.recorder";
  static constexpr std::string_view kSummary = "records any packet";
  static constexpr AnyInputPort kIn{"in", "anything"};
  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };
  static Contract contract() { return Contract{}.input(kIn); }
  explicit Recorder(const Params&) {}
};

// test.filter: in image (image); out image (image). For chains and cycles.
class Filter final : public Inert {
 public:
  static constexpr std::string_view kName = "test.filter";
  static constexpr std::string_view kSummary = "image to image";
  static constexpr InputPort<Image> kIn{"image", "input"};
  static constexpr OutputPort<Image> kOut{"image", "output"};
  struct Params {
    static void declare(ParamBinder<Params>&) {}
  };
  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Filter(const Params&) {}
};

// test.model: a source reading a model an earlier run may write (may_not_exist) and a names file
// that must exist.  out image (image).
class ModelReader final : public Inert {
 public:
  static constexpr std::string_view kName = "test.model";
  static constexpr std::string_view kSummary = "source with a model file";
  static constexpr OutputPort<Image> kImage{"image", "frames"};
  struct Params {
    std::string model;
    std::string names;
    static void declare(ParamBinder<Params>& b) {
      b.field("model", &Params::model, "written by a training run").path().may_not_exist();
      b.field("names", &Params::names, "class names").path();
    }
  };
  static Contract contract() { return Contract{}.output(kImage); }
  explicit ModelReader(const Params&) {}
};

// test.reframe: in image (image); out image (image); a frame parameter validate checks against
// the pipeline's frame tree.
class Reframe final : public Inert {
 public:
  static constexpr std::string_view kName = "test.reframe";
  static constexpr std::string_view kSummary = "image to image, names a target frame";
  static constexpr InputPort<Image> kIn{"image", "input"};
  static constexpr OutputPort<Image> kOut{"image", "output"};
  struct Params {
    std::string target_frame = "body";
    static void declare(ParamBinder<Params>& b) {
      b.field("target_frame", &Params::target_frame, "a frame of the tree").frame_name();
    }
  };
  static Contract contract() { return Contract{}.input(kIn).output(kOut); }
  explicit Reframe(const Params&) {}
};

// Lets Registrar::add<S>() (the plugin path: binder, specs, cross checks) fill a Registry.
class RegistryRegistrar final : public Registrar {
 public:
  explicit RegistryRegistrar(core::Registry& registry) : registry_(registry) {}
  void add_stage(StageInfo info) override { registry_.add_stage(std::move(info), "test-stages"); }
  void add_packet_type(PacketTypeInfo) override {}

 private:
  core::Registry& registry_;
};

inline void register_test_stages(core::Registry& registry) {
  RegistryRegistrar registrar(registry);
  registrar.add<Camera>();
  registrar.add<Rectify>();
  registrar.add<StereoBm>();
  registrar.add<StereoSgbm>();
  registrar.add<Writer>();
  registrar.add<Recorder>();
  registrar.add<Filter>();
  registrar.add<ModelReader>();
  registrar.add<Reframe>();
}

}  // namespace visionpipe::test
