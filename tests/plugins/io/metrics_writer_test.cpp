// io.metrics_writer through the one-stage harness: exact CSV and JSON, columns in first-seen
// order, complete files after a failure, and the errors a user can cause.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Metrics;
using visionpipe::Packet;

std::string writer_yaml(const std::string& params) { return "stage: io.metrics_writer\nparams: " + params + "\n"; }

// Frames 0..2 with timestamps 0, 40 ms, 80 ms; frame 1 adds a metric, frame 2 lacks one.
void push_three_frames(visionpipe::testing::StageHarness& h) {
  const std::vector<Metrics> frames = {
      {{{"mean_px", 1.5}, {"bad_pct", 2.0}}},
      {{{"bad_pct", 0.1}, {"time_ms", 3.0}, {"mean_px", -4.25}}},
      {{{"time_ms", 1e-7}, {"bad_pct", 1e20}}},
  };
  for (size_t k = 0; k < frames.size(); ++k) {
    h.push("metrics", Packet::make(frames[k], k, static_cast<std::int64_t>(k) * 40'000'000));
    h.run_frame();
  }
}

TEST(MetricsWriter, CsvIsExact) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{path: per_frame.csv}"), dir.path());
  push_three_frames(h);
  h.close();
  // Names of one packet come sorted (std::map); across frames, new names are appended.
  EXPECT_EQ(read_text(dir / "per_frame.csv"),
            "frame_index,timestamp_ns,bad_pct,mean_px,time_ms\n"
            "0,0,2,1.5,\n"
            "1,40000000,0.1,-4.25,3\n"
            "2,80000000,1e+20,,1e-07\n");
  EXPECT_EQ(h.metrics().values.at("rows_count"), 3);
  EXPECT_EQ(entries(dir.path()), (std::vector<std::string>{"per_frame.csv"}));  // no temporary left
}

TEST(MetricsWriter, JsonIsExact) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{path: tables/per_frame.json, format: json}"), dir.path());
  push_three_frames(h);
  h.close();
  EXPECT_EQ(read_text(dir / "tables/per_frame.json"), R"([
  {
    "frame_index": 0,
    "timestamp_ns": 0,
    "bad_pct": 2.0,
    "mean_px": 1.5
  },
  {
    "frame_index": 1,
    "timestamp_ns": 40000000,
    "bad_pct": 0.1,
    "mean_px": -4.25,
    "time_ms": 3.0
  },
  {
    "frame_index": 2,
    "timestamp_ns": 80000000,
    "bad_pct": 1e+20,
    "time_ms": 1e-07
  }
]
)");
}

TEST(MetricsWriter, NonFiniteValuesAndNamesNeedingQuotes) {
  ScratchDir dir;
  const Metrics m{{{"a,b", std::numeric_limits<double>::quiet_NaN()},
                   {"say \"hi\"", std::numeric_limits<double>::infinity()}}};
  auto csv = make_stage(writer_yaml("{path: m.csv}"), dir.path());
  auto json = make_stage(writer_yaml("{path: m.json, format: json}"), dir.path());
  for (auto* h : {&csv, &json}) {
    h->push("metrics", Packet::make(m, 0, 0));
    h->run_frame();
    h->close();
  }
  EXPECT_EQ(read_text(dir / "m.csv"), "frame_index,timestamp_ns,\"a,b\",\"say \"\"hi\"\"\"\n0,0,nan,inf\n");
  EXPECT_EQ(read_text(dir / "m.json"),
            "[\n  {\n    \"frame_index\": 0,\n    \"timestamp_ns\": 0,\n    \"a,b\": null,\n"
            "    \"say \\\"hi\\\"\": null\n  }\n]\n");
}

TEST(MetricsWriter, AFailedFrameLeavesACompleteFileOfTheFramesBefore) {
  ScratchDir dir;
  auto h = make_stage(writer_yaml("{path: m.csv}"), dir.path());
  h.push("metrics", Packet::make(Metrics{{{"x_px", 1.0}}}, 0, 0));
  h.run_frame();
  h.push("metrics", Packet::make(Metrics{{{"frame_index", 5.0}}}, 1, 1));
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1"), std::string::npos) << message;
  EXPECT_NE(message.find("'frame_index'"), std::string::npos) << message;
  h.close();
  EXPECT_EQ(read_text(dir / "m.csv"), "frame_index,timestamp_ns,x_px\n0,0,1\n");
}

TEST(MetricsWriter, RefusesTheRunsOwnReportFiles) {
  ScratchDir dir;
  for (const char* reserved : {"metrics.json", "timing.json"}) {
    auto h = make_stage(writer_yaml(std::string("{path: ") + reserved + ", format: json}"), dir.path());
    h.push("metrics", Packet::make(Metrics{{{"x", 1.0}}}, 0, 0));
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find(reserved), std::string::npos) << message;
    EXPECT_FALSE(fs::exists(dir / reserved));
  }
}

TEST(MetricsWriter, BadParams) {
  ScratchDir dir;
  std::string message = error_of([&] { make_stage(writer_yaml("{}"), dir.path()); });
  EXPECT_NE(message.find("path"), std::string::npos) << message;
  message = error_of([&] { make_stage(writer_yaml("{path: m.xml, format: xml}"), dir.path()); });
  EXPECT_NE(message.find("csv, json"), std::string::npos) << message;
}

}  // namespace
