// Validation stays linear in the document's size: a 50 000-node chain, 50 000 errors, a cycle of
// 50 000 nodes beside many small ones, and megabyte-long names. These tests assert what was found;
// their CTest TIMEOUT (CMakeLists.txt) is what catches a quadratic step.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;

constexpr size_t kNodes = 50000;

// camera -> f1 -> f2 -> ... -> f<n-1>, one node per line.
std::string chain(size_t nodes) {
  std::string yaml = "nodes:\n  - {id: f0, stage: test.camera, params: {pattern: ''}}\n";
  yaml.reserve(nodes * 56);
  // Appended piece by piece: "literal" + std::string trips GCC 12's false -Wrestrict warning.
  for (size_t i = 1; i < nodes; ++i) {
    yaml += "  - {id: f";
    yaml += std::to_string(i);
    yaml += ", stage: test.filter, inputs: {image: f";
    yaml += std::to_string(i - 1);
    yaml += ".image}}\n";
  }
  return yaml;
}

class Scale : public ::testing::Test {
 protected:
  Scale() { register_test_stages(registry_); }
  core::ValidationResult validate(const std::string& yaml) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, data_dir() / "big.yaml"), registry_);
  }
  core::Registry registry_;
};

TEST_F(Scale, AFiftyThousandNodeChainValidatesInOrder) {
  const auto result = validate(chain(kNodes));
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  ASSERT_EQ(result.pipeline.nodes.size(), kNodes);
  for (size_t i = 0; i < kNodes; ++i) {
    std::string id = "f";
    id += std::to_string(i);
    ASSERT_EQ(result.pipeline.nodes[i].id, id);
  }
}

TEST_F(Scale, FiftyThousandDanglingInputsAreAllFoundAndFewListed) {
  std::string yaml = chain(kNodes);
  for (size_t i = 0; i < kNodes; ++i)
    yaml += "  - {id: g" + std::to_string(i) + ", stage: test.filter, inputs: {image: missing" + std::to_string(i) +
            ".image}}\n";
  const auto result = validate(yaml);
  EXPECT_EQ(count_errors(result.diagnostics), kNodes);
  EXPECT_THAT(core::format_diagnostics(result.diagnostics), HasSubstr("... and 49900 more errors"));
}

TEST_F(Scale, ManySmallCyclesAndOneLongOneAreEachReportedOnce) {
  std::string yaml = chain(kNodes);
  // 10 000 pairs that feed each other: a cycle through 2 nodes each...
  const size_t pairs = 10000;
  for (size_t i = 0; i < pairs; ++i) {
    std::string a = "a", b = "b";  // += : see chain()
    a += std::to_string(i);
    b += std::to_string(i);
    yaml += "  - {id: " + a + ", stage: test.filter, inputs: {image: " + b + ".image}}\n";
    yaml += "  - {id: " + b + ", stage: test.filter, inputs: {image: " + a + ".image}}\n";
  }
  // ... and a ring of 20 000 nodes.
  const size_t ring = 20000;
  for (size_t i = 0; i < ring; ++i)
    yaml += "  - {id: r" + std::to_string(i) + ", stage: test.filter, inputs: {image: r" +
            std::to_string((i + ring - 1) % ring) + ".image}}\n";
  const auto result = validate(yaml);
  size_t cycles = 0;
  for (const auto& d : result.diagnostics) cycles += d.kind == core::kind::kCycle;
  EXPECT_EQ(cycles, pairs + 1);
}

TEST_F(Scale, MegabyteLongNamesAreReportedWithoutAnEditDistanceTable) {
  const std::string long_id(1 << 20, 'n');
  const std::string yaml = "nodes:\n  - {id: f0, stage: test.camera, params: {pattern: ''}}\n  - {id: " + long_id +
                           ", stage: test.filter, inputs: {image: " + long_id + "x.image}}\n  - {id: " + long_id +
                           "y, stage: test." + long_id + "}\n";
  const auto result = validate(yaml);
  EXPECT_NE(find_diagnostic(result.diagnostics, core::kind::kDanglingReference), nullptr);
  EXPECT_NE(find_diagnostic(result.diagnostics, core::kind::kUnknownStage), nullptr);
}

}  // namespace
}  // namespace visionpipe::test
