// hello.invert — inverts an image: out = max_value - in, for every channel, saturated to the type.
//
// Purpose: the smallest useful out-of-tree plugin; copy this project to start your own.
// Ports:   in  image (image)   out image (image): same size, type and camera as the input
// Params:  max_value  double, default 255, range [0, 65535]: the value each pixel is subtracted
//                     from (255 inverts 8-bit images, 65535 16-bit ones, 1 float images in [0, 1])
//
//   - id: negative
//     stage: hello.invert
//     params: {max_value: 255}
//     inputs: {image: camera.image}
#include <utility>

#include <opencv2/core.hpp>
#include <visionpipe/visionpipe.hpp>

namespace hello {

class Invert final : public visionpipe::Stage {
 public:
  static constexpr std::string_view kName = "hello.invert";
  static constexpr std::string_view kSummary = "inverts an image: max_value - pixel";
  static constexpr visionpipe::InputPort<visionpipe::Image> kIn{"image", "image to invert"};
  static constexpr visionpipe::OutputPort<visionpipe::Image> kOut{"image", "the inverted image"};

  struct Params {
    double max_value = 255.0;
    static void declare(visionpipe::ParamBinder<Params>& b) {
      b.field("max_value", &Params::max_value, "value each pixel is subtracted from")
          .range(0.0, 65535.0);
    }
  };

  static visionpipe::Contract contract() { return visionpipe::Contract{}.input(kIn).output(kOut); }

  explicit Invert(const Params& params) : params_(params) {}

  void process(visionpipe::ProcessContext& ctx) override {
    const visionpipe::Image& in = ctx.require(kIn);
    VP_CHECK(!in.mat.empty(), "hello.invert: frame " << ctx.frame_index() << " has an empty image");
    // A new Mat every frame: the input is shared with other stages and must not be written, and the
    // output is shared downstream once emitted, so it cannot be reused for the next frame either.
    visionpipe::Image out;
    out.camera = in.camera;
    cv::subtract(cv::Scalar::all(params_.max_value), in.mat, out.mat);
    ctx.put(kOut, std::move(out));
  }

 private:
  Params params_;
};

}  // namespace hello

VISIONPIPE_PLUGIN("hello", "0.1.0", "example out-of-tree plugin: hello.invert") {
  registrar.add<hello::Invert>();
}
