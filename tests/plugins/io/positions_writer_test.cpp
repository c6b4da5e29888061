// io.positions_writer through the one-stage harness.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "../stage_test_support.hpp"

namespace {

using visionpipe::Points3D;
using vp_test::error_of;
using vp_test::make_stage;
using vp_test::ScratchDir;

TEST(PositionsWriter, CsvInMillimetresWrittenAtClose) {
  ScratchDir dir;
  auto h = make_stage("stage: io.positions_writer\nparams: {path: out/positions.csv}\n", dir.path());
  h.push("points", Points3D{{{0.001, -0.0025, 0.7}}, {0}, "left_rectified"});
  h.run_frame();
  h.push("points", Points3D{{}, {}, "left_rectified"});  // a frame without a point: no row
  h.run_frame();
  h.push("points", Points3D{{{0.5, 0.25, 1.0}, {0, 0, 2}}, {}, "a,b"});  // no ids; a name needing quotes
  h.run_frame();
  EXPECT_FALSE(std::filesystem::exists(dir / "out/positions.csv")) << "written only at close";
  h.close();
  EXPECT_EQ(vp_test::read_text(dir / "out/positions.csv"),
            "frame_index,timestamp_ns,id,x_mm,y_mm,z_mm,frame\n"
            "0,0,0,1,-2.5,700,left_rectified\n"
            "2,0,,500,250,1000,\"a,b\"\n"
            "2,0,,0,0,2000,\"a,b\"\n");
  EXPECT_EQ(vp_test::entries(dir / "out"), std::vector<std::string>{"positions.csv"});
  EXPECT_DOUBLE_EQ(h.metrics().values.at("rows_count"), 3.0);
}

TEST(PositionsWriter, JsonInMetres) {
  ScratchDir dir;
  auto h = make_stage("stage: io.positions_writer\nparams: {path: p.json, format: json, unit: m}\n", dir.path());
  h.push("points", Points3D{{{0.1, 0.2, std::nan("")}}, {3}, "left"});
  h.run_frame();
  h.close();
  const auto j = nlohmann::json::parse(vp_test::read_text(dir / "p.json"));
  EXPECT_EQ(j["unit"], "m");
  ASSERT_EQ(j["frames"].size(), 1u);
  EXPECT_EQ(j["frames"][0]["frame"], "left");
  EXPECT_EQ(j["frames"][0]["points"][0]["id"], 3);
  EXPECT_DOUBLE_EQ(j["frames"][0]["points"][0]["x"].get<double>(), 0.1);
  EXPECT_TRUE(j["frames"][0]["points"][0]["z"].is_null());
}

TEST(PositionsWriter, IdsOfTheWrongLengthAndReservedNamesAreRefused) {
  ScratchDir dir;
  auto h = make_stage("stage: io.positions_writer\nparams: {path: p.csv}\n", dir.path());
  h.push("points", Points3D{{{0, 0, 1}, {0, 0, 2}}, {1}, "left"});
  EXPECT_NE(error_of([&] { h.run_frame(); }).find("2 points but 1 ids"), std::string::npos);
  auto reserved = make_stage("stage: io.positions_writer\nparams: {path: metrics.json}\n", dir.path());
  reserved.push("points", Points3D{});
  EXPECT_NE(error_of([&] { reserved.run_frame(); }).find("metrics.json"), std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: io.positions_writer\nparams: {format: xml}\n", dir.path()); })
                .find("path"),
            std::string::npos);
}

}  // namespace
