// The SDK's warning checks (ParamBinder::warn_check) and validate-only parameters
// (ParamBinder::validate_only): what check_all returns, and how the validator reports a warning
// (severity warning, kind param_warning, file:line of the key, node, key) without failing.
#include <gtest/gtest.h>

#include <memory>

#include <visionpipe/plugin.hpp>

#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

namespace core = visionpipe::core;
using visionpipe::IssueSeverity;
using visionpipe::ParamBinder;
using visionpipe::ParamIssue;
using visionpipe::ParamValues;

// A window that should fit the declared image width (validate_only), else a warning; and an error
// cross check, to see both kinds side by side.
struct WindowParams {
  int window = 8;
  int step = 1;
  static void declare(ParamBinder<WindowParams>& b) {
    b.field("window", &WindowParams::window, "window side").unit("px").range(1, 1024);
    b.field("step", &WindowParams::step, "step").range(1, 1024);
    b.validate_only("expected_width_px", 0, "width of the images, for the warning; 0 = no check").unit("px").min(0);
    b.cross_check([](const WindowParams& p, std::vector<ParamIssue>& issues) {
      if (p.step > p.window) issues.push_back({"step", "must not exceed window"});
    });
    b.warn_check([](const WindowParams& p, const ParamValues& values, std::vector<ParamIssue>& issues) {
      const int width = visionpipe::param_as<int>(values, "expected_width_px");
      if (width > 0 && p.window > width)
        issues.push_back({"window", "is wider than the declared images (" + std::to_string(width) + " px)"});
    });
  }
};

class NoOpStage final : public visionpipe::Stage {
 public:
  void process(visionpipe::ProcessContext&) override {}
};

visionpipe::StageInfo window_stage(std::shared_ptr<WindowParams>* decoded) {
  auto binder = std::make_shared<ParamBinder<WindowParams>>();
  WindowParams::declare(*binder);
  visionpipe::StageInfo info;
  info.name = "test.window";
  info.summary = "a source with a warning check";
  info.contract.outputs.push_back({"out", "image", true, "nothing"});
  info.contract.params = binder->specs();
  info.contract.check_params = [binder](const ParamValues& v) { return binder->check_all(v); };
  info.create = [binder, decoded](const ParamValues& v) -> std::unique_ptr<visionpipe::Stage> {
    if (decoded) *decoded = std::make_shared<WindowParams>(binder->decode(v));
    return std::make_unique<NoOpStage>();
  };
  return info;
}

ParamValues values_of(int window, int step, int width) {
  ParamValues v;
  v.set("window", std::int64_t{window});
  v.set("step", std::int64_t{step});
  v.set("expected_width_px", std::int64_t{width});
  return v;
}

TEST(ParamWarnings, CheckAllMarksWarningsAndErrorsApart) {
  ParamBinder<WindowParams> b;
  WindowParams::declare(b);
  EXPECT_TRUE(b.check_all(values_of(8, 1, 0)).empty()) << "width 0: no check";
  EXPECT_TRUE(b.check_all(values_of(8, 1, 8)).empty()) << "window == width fits";
  auto issues = b.check_all(values_of(16, 32, 8));
  ASSERT_EQ(issues.size(), 2u);
  EXPECT_EQ(issues[0].key, "step");
  EXPECT_EQ(issues[0].severity, IssueSeverity::kError);
  EXPECT_EQ(issues[1].key, "window");
  EXPECT_EQ(issues[1].severity, IssueSeverity::kWarning);
}

TEST(ParamWarnings, ValidateOnlyParametersAreDeclaredButNotDecoded) {
  ParamBinder<WindowParams> b;
  WindowParams::declare(b);
  ASSERT_EQ(b.specs().size(), 3u);
  const auto& spec = b.specs()[2];
  EXPECT_EQ(spec.name, "expected_width_px");
  EXPECT_EQ(spec.type, visionpipe::ParamType::kInt);
  EXPECT_EQ(std::get<std::int64_t>(spec.default_value), 0);
  EXPECT_EQ(spec.unit, "px");
  const WindowParams p = b.decode(values_of(5, 2, 640));
  EXPECT_EQ(p.window, 5);
  EXPECT_EQ(p.step, 2);
  EXPECT_THROW(visionpipe::param_as<int>(ParamValues{}, "expected_width_px"), visionpipe::Error);
}

class ValidatorWarnings : public ::testing::Test {
 protected:
  ValidatorWarnings() { registry_.add_stage(window_stage(&decoded_)); }
  core::ValidationResult validate(const std::string& yaml) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, "warn.yaml"), registry_);
  }
  core::Registry registry_;
  std::shared_ptr<WindowParams> decoded_;
};

TEST_F(ValidatorWarnings, AWarningNamesFileLineNodeAndKeyAndValidationPasses) {
  const auto result = validate(
      "nodes:\n"
      "  - id: source\n"
      "    stage: test.window\n"
      "    params:\n"
      "      window: 64\n"
      "      expected_width_px: 32\n");
  EXPECT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  ASSERT_EQ(result.diagnostics.size(), 1u) << core::format_diagnostics(result.diagnostics);
  const core::Diagnostic& d = result.diagnostics[0];
  EXPECT_EQ(d.severity, core::Severity::kWarning);
  EXPECT_EQ(d.kind, core::kind::kParamWarning);
  EXPECT_EQ(d.loc.file, "warn.yaml");
  EXPECT_EQ(d.loc.line, 5) << "the line of the key the warning is about";
  EXPECT_EQ(d.node_id, "source");
  EXPECT_EQ(d.key, "window");
  const std::string text = core::format_diagnostic(d);
  EXPECT_NE(text.find("warn.yaml:5:"), std::string::npos) << text;
  EXPECT_NE(text.find(": warning: node 'source', key 'window': is wider"), std::string::npos) << text;
  EXPECT_NE(text.find("[param_warning]"), std::string::npos) << text;
  ASSERT_EQ(result.pipeline.nodes.size(), 1u);
}

TEST_F(ValidatorWarnings, NoWarningWhenTheCheckPassesAndErrorsStayErrors) {
  auto result = validate("nodes:\n  - id: source\n    stage: test.window\n    params: {window: 16, expected_width_px: 32}\n");
  EXPECT_TRUE(result.ok());
  EXPECT_TRUE(result.diagnostics.empty()) << core::format_diagnostics(result.diagnostics);
  result = validate(
      "nodes:\n  - id: source\n    stage: test.window\n    params: {window: 64, step: 65, expected_width_px: 32}\n");
  EXPECT_FALSE(result.ok()) << "the cross check's error still fails validation";
  ASSERT_EQ(result.diagnostics.size(), 2u) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(result.diagnostics[0].severity, core::Severity::kError);
  EXPECT_EQ(result.diagnostics[0].key, "step");
  EXPECT_EQ(result.diagnostics[1].severity, core::Severity::kWarning);
  EXPECT_EQ(result.diagnostics[1].key, "window");
  // A validate_only parameter is range-checked like any other.
  result = validate("nodes:\n  - id: source\n    stage: test.window\n    params: {expected_width_px: -1}\n");
  EXPECT_FALSE(result.ok());
  ASSERT_FALSE(result.diagnostics.empty());
  EXPECT_EQ(result.diagnostics[0].kind, core::kind::kOutOfRange);
  EXPECT_EQ(result.diagnostics[0].key, "expected_width_px");
}

TEST_F(ValidatorWarnings, AWarnedPipelineStillBuildsItsStage) {
  const auto result = validate("nodes:\n  - id: source\n    stage: test.window\n    params: {window: 64, expected_width_px: 32}\n");
  ASSERT_TRUE(result.ok());
  const auto& node = result.pipeline.nodes.at(0);
  auto stage = registry_.create_stage(*node.stage, node.params);
  ASSERT_TRUE(stage);
  ASSERT_TRUE(decoded_);
  EXPECT_EQ(decoded_->window, 64);
}

}  // namespace
