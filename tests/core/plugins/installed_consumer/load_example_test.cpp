// Loads share/examples/hello-plugin, built out of tree against the installed package, with the
// installed libvisionpipe, and runs its stage on a small image. The plugin folder comes from
// VP_EXAMPLE_PLUGIN_DIR (set by install_test.cmake).
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "visionpipe/core/registry.hpp"
#include "visionpipe/visionpipe.hpp"

namespace {

// Just enough of a ProcessContext to call process() once on one frame.
class OneFrameContext final : public visionpipe::ProcessContext {
 public:
  std::map<std::string, visionpipe::Packet, std::less<>> inputs, outputs;

  std::uint64_t frame_index() const override { return 0; }
  std::int64_t timestamp_ns() const override { return 0; }
  const visionpipe::Packet* input(std::string_view port) const override {
    auto it = inputs.find(port);
    return it == inputs.end() ? nullptr : &it->second;
  }
  std::span<const visionpipe::Packet> packets(std::string_view port) const override {
    auto it = inputs.find(port);
    return it == inputs.end() ? std::span<const visionpipe::Packet>{} : std::span(&it->second, 1);
  }
  void emit(std::string_view port, visionpipe::Packet packet) override {
    outputs[std::string(port)] = std::move(packet);
  }
  void emit_at(std::string_view port, size_t index, visionpipe::Packet packet) override {
    outputs[std::string(port) + "[" + std::to_string(index) + "]"] = std::move(packet);
  }
  void set_timestamp_ns(std::int64_t) override {}
  void end_of_stream() override {}
  bool stop_requested() const override { return false; }
  void log(visionpipe::LogLevel, std::string_view) const override {}
};

TEST(InstalledPackage, LoadsAndRunsTheExamplePlugin) {
  const char* dir = std::getenv("VP_EXAMPLE_PLUGIN_DIR");
  ASSERT_NE(dir, nullptr) << "run through install_test.cmake, which sets VP_EXAMPLE_PLUGIN_DIR";

  visionpipe::core::Registry registry;
  registry.load_directory(dir);
  for (const auto& e : registry.errors()) ADD_FAILURE() << e.message;
  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.plugins()[0].name, "hello");
  EXPECT_EQ(registry.plugins()[0].api_version, visionpipe::kApiVersion);
  const auto* entry = registry.find_stage("hello.invert");
  ASSERT_NE(entry, nullptr);
  ASSERT_EQ(entry->info.contract.params.size(), 1u);
  EXPECT_EQ(entry->info.contract.params[0].name, "max_value");

  auto stage = registry.create_stage(*entry, visionpipe::ParamValues({{"max_value", 255.0}}));
  cv::Mat mat(2, 2, CV_8UC1);
  mat.at<uchar>(0, 0) = 0;
  mat.at<uchar>(0, 1) = 10;
  mat.at<uchar>(1, 0) = 200;
  mat.at<uchar>(1, 1) = 255;
  OneFrameContext ctx;
  ctx.inputs["image"] = visionpipe::Packet::make(visionpipe::Image{mat, "left"});
  stage->process(ctx);
  ASSERT_EQ(ctx.outputs.count("image"), 1u);
  const auto out = ctx.outputs["image"].as<visionpipe::Image>();
  EXPECT_EQ(out->camera, "left");
  ASSERT_EQ(out->mat.type(), CV_8UC1);
  EXPECT_EQ(out->mat.at<uchar>(0, 0), 255);
  EXPECT_EQ(out->mat.at<uchar>(0, 1), 245);
  EXPECT_EQ(out->mat.at<uchar>(1, 0), 55);
  EXPECT_EQ(out->mat.at<uchar>(1, 1), 0);
}

}  // namespace
