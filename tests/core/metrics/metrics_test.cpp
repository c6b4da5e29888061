// Declared metrics: exact names, {int} and {name:text} placeholders, what is undeclared, malformed
// declarations; and every stage of the real plugins and the test plugin declares well-formed ones.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <visionpipe/core/metrics.hpp>
#include <visionpipe/core/registry.hpp>
#include <visionpipe/visionpipe.hpp>

namespace {

using visionpipe::Metrics;
using visionpipe::MetricGoal;
using visionpipe::MetricSpec;
using visionpipe::core::find_metric_spec;
using visionpipe::core::metric_name_matches;
using visionpipe::core::metric_spec_problems;
using visionpipe::core::MetricPlaceholders;
using visionpipe::core::undeclared_metrics;
using visionpipe::core::undeclared_metrics_message;

std::vector<MetricSpec> specs(std::initializer_list<const char*> names) {
  std::vector<MetricSpec> out;
  for (const char* n : names) out.push_back({n, "mm", MetricGoal::kLower, "doc"});
  return out;
}

TEST(MetricNames, ExactNamesMatchOnlyThemselves) {
  EXPECT_TRUE(metric_name_matches("rmse_mm", "rmse_mm"));
  EXPECT_FALSE(metric_name_matches("rmse_mm", "rmse_mm2"));
  EXPECT_FALSE(metric_name_matches("rmse_mm", "rmse"));
}

TEST(MetricNames, IntegerPlaceholdersTakeDigitsAndAMinus) {
  MetricPlaceholders values;
  ASSERT_TRUE(metric_name_matches("frame{frame}_id{id}_error_mm", "frame12_id-3_error_mm", &values));
  EXPECT_EQ(values.at("frame"), "12");
  EXPECT_EQ(values.at("id"), "-3");
  EXPECT_FALSE(metric_name_matches("frame{frame}_error_mm", "frame_error_mm"));
  EXPECT_FALSE(metric_name_matches("frame{frame}_error_mm", "framex_error_mm"));
  EXPECT_FALSE(metric_name_matches("frame{frame}_error_mm", "frame1_id2_error_mm"));
  EXPECT_TRUE(metric_name_matches("frame{frame:int}_error_mm", "frame7_error_mm"));
}

TEST(MetricNames, TextPlaceholdersTakeAnyNonEmptyName) {
  MetricPlaceholders values;
  ASSERT_TRUE(metric_name_matches("{mask:text}_bad_1px_pct", "non_occ_bad_1px_pct", &values));
  EXPECT_EQ(values.at("mask"), "non_occ");
  EXPECT_FALSE(metric_name_matches("{mask:text}_bad_1px_pct", "bad_1px_pct"));
  EXPECT_FALSE(metric_name_matches("{mask:text}_bad_1px_pct", "_bad_1px_pct"));
}

TEST(MetricNames, ExactDeclarationsWinOverPatterns) {
  const auto declared = specs({"{mask:text}_count", "frames_count"});
  const auto m = find_metric_spec(declared, "frames_count");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->spec->name, "frames_count");
  EXPECT_TRUE(m->placeholders.empty());
  const auto p = find_metric_spec(declared, "boxes_count");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->spec->name, "{mask:text}_count");
  EXPECT_FALSE(find_metric_spec(declared, "count"));
}

TEST(MetricNames, UndeclaredKeysAreListedWithStageAndNode) {
  const auto declared = specs({"frames_count", "frame{frame}_error_mm"});
  Metrics m;
  m.values = {{"frames_count", 1}, {"frame3_error_mm", 2}, {"mean_error", 3}, {"frame3_err_mm", 4}};
  EXPECT_EQ(undeclared_metrics(declared, m), (std::vector<std::string>{"frame3_err_mm", "mean_error"}));
  const std::string message = undeclared_metrics_message("eval.thing", "score", declared, m);
  for (const char* part : {"stage eval.thing", "node 'score'", "'frame3_err_mm', 'mean_error'",
                           "declared: frames_count, frame{frame}_error_mm", "Contract::metric"})
    EXPECT_NE(message.find(part), std::string::npos) << part << " missing from: " << message;
  m.values.erase("mean_error");
  m.values.erase("frame3_err_mm");
  EXPECT_EQ(undeclared_metrics_message("eval.thing", "score", declared, m), "");
}

TEST(MetricNames, MalformedDeclarationsAreProblems) {
  const auto problems =
      metric_spec_problems(specs({"", "a{frame", "b{}", "c{x:float}", "d{x}{y}", "e{n}1", "ok", "ok", "f}"}));
  ASSERT_EQ(problems.size(), 8u);
  EXPECT_NE(problems[0].find("empty name"), std::string::npos);
  EXPECT_NE(problems[1].find("not closed"), std::string::npos);
  EXPECT_NE(problems[2].find("needs a name"), std::string::npos);
  EXPECT_NE(problems[3].find("neither int nor text"), std::string::npos);
  EXPECT_NE(problems[4].find("need text between them"), std::string::npos);
  EXPECT_NE(problems[5].find("digit right after"), std::string::npos);
  EXPECT_NE(problems[6].find("declared twice"), std::string::npos);
  EXPECT_NE(problems[7].find("without '{'"), std::string::npos);
  EXPECT_TRUE(metric_spec_problems(specs({"frame{frame}_id{id}_error_mm", "{mask:text}_density_pct"})).empty());
}

TEST(MetricNames, EveryStageDeclaresWellFormedMetrics) {
  visionpipe::core::Registry registry;
  registry.load_directories({VISIONPIPE_PLUGIN_DIR, VISIONPIPE_TEST_PLUGIN_DIR}, false);
  ASSERT_TRUE(registry.errors().empty()) << registry.errors().front().message;
  size_t declaring = 0;
  for (const std::string& name : registry.stage_names()) {
    const auto& metrics = registry.find_stage(name)->info.contract.metrics;
    declaring += !metrics.empty();
    for (const std::string& problem : metric_spec_problems(metrics)) ADD_FAILURE() << name << ": " << problem;
    for (const MetricSpec& spec : metrics) EXPECT_FALSE(spec.doc.empty()) << name << ": " << spec.name;
  }
  EXPECT_GE(declaring, 20u);  // most real stages report metrics, and the test plugin's nine
}

}  // namespace
