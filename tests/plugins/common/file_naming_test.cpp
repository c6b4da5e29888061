// Output file naming of the per-frame writers (visionpipe/common/file_naming.hpp).
#include <gtest/gtest.h>

#include <string>

#include "visionpipe/common/file_naming.hpp"

namespace {

namespace common = visionpipe::common;

TEST(FileNaming, IndexPlaceholdersExpandWithAndWithoutPadding) {
  EXPECT_EQ(common::expand_stem("disparity_{index:06}", 42), "disparity_000042");
  EXPECT_EQ(common::expand_stem("f{index}_{index:03}", 7), "f7_007");
  EXPECT_EQ(common::expand_stem("x{index:02}", 1234), "x1234") << "padding never truncates";
}

TEST(FileNaming, UnusablePatternsSayWhy) {
  EXPECT_EQ(common::stem_pattern_problem("points_{index}"), "");
  EXPECT_NE(common::stem_pattern_problem("").find("empty"), std::string::npos);
  EXPECT_NE(common::stem_pattern_problem("out/{index}").find("directory"), std::string::npos);
  EXPECT_NE(common::stem_pattern_problem("same").find("{index}"), std::string::npos);
  EXPECT_NE(common::stem_pattern_problem("f{index").find("unclosed"), std::string::npos);
  EXPECT_NE(common::stem_pattern_problem("f{frame}").find("unknown placeholder"), std::string::npos);
}

}  // namespace
