// io.stamped_images through the one-stage harness: the EuRoC micro recording's cameras of the
// shared data folder (timestamps from data.csv and from the file names) and small folders the
// tests write for the other layouts and for every error a user can cause.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/types.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"
#include "recorded_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

std::string stamped_yaml(const std::string& params) { return "stage: io.stamped_images\nparams: " + params + "\n"; }

std::vector<std::string> sources_of(const visionpipe::testing::StageHarness& h) {
  std::vector<std::string> sources;
  for (const auto& image : h.outputs_as<Image>("image")) sources.push_back(image->source);
  return sources;
}

// A 4x3 grey image of value `value` at `file`.
void write_image(const fs::path& file, int value = 7) {
  fs::create_directories(file.parent_path());
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(3, 4, CV_8UC1, cv::Scalar(value))));
}

TEST(StampedImages, ReplaysEurocCam0AtTheTimestampsOfItsCsv) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path cam0 = vp_stereo_test::euroc_micro_dir() / "mav0/cam0";
  auto h = make_stage(stamped_yaml("{folder: data, csv: data.csv, color: gray, camera: cam0}"), cam0);
  EXPECT_EQ(run_all(h), 95);
  const std::vector<std::int64_t> expected = csv_timestamps(cam0 / "data.csv");
  ASSERT_EQ(expected.size(), 95u);
  EXPECT_EQ(stamps_of(h.outputs("image")), expected);
  const auto images = h.outputs_as<Image>("image");
  for (size_t i = 0; i < images.size(); ++i) {
    ASSERT_EQ(images[i]->camera, "cam0");
    ASSERT_EQ(images[i]->mat.size(), cv::Size(752, 480));
    ASSERT_EQ(images[i]->mat.type(), CV_8UC1);
    ASSERT_EQ(images[i]->source, (cam0 / "data" / (std::to_string(expected[i]) + ".png")).string());
  }
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 95);
}

TEST(StampedImages, ReplaysEurocCam1AtTheTimestampsOfItsFileNames) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = vp_stereo_test::euroc_micro_dir() / "mav0";
  auto h = make_stage(stamped_yaml("{folder: cam1/data, timestamps: from_names, camera: cam1}"), mav0);
  EXPECT_EQ(run_all(h), 95);
  // cam1's 95 images carry cam0's stamps (hardware-synchronised).
  EXPECT_EQ(stamps_of(h.outputs("image")), csv_timestamps(mav0 / "cam0/data.csv"));
  EXPECT_EQ(h.outputs_as<Image>("image")[0]->mat.type(), CV_8UC3);  // color is the default
  EXPECT_EQ(h.outputs_as<Image>("image")[0]->camera, "cam1");
}

TEST(StampedImages, EurocCam1CsvNamesFourImagesThatDoNotExist) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path cam1 = vp_stereo_test::euroc_micro_dir() / "mav0/cam1";
  auto h = make_stage(stamped_yaml("{folder: data, csv: data.csv}"), cam1);
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find((cam1 / "data.csv").string() + ":97: the listed file '" +
                         (cam1 / "data/1403715278012143104.png").string() + "' does not exist"),
            std::string::npos)
      << message;
  // Only the selected rows must exist: the first 95 do.
  auto first = make_stage(stamped_yaml("{folder: data, csv: data.csv, limit: 95, color: gray}"), cam1);
  EXPECT_EQ(run_all(first), 95);
}

TEST(StampedImages, FileNamesInSecondsKeepTheirNanoseconds) {
  ScratchDir dir;
  // TUM's rgb/ names, out of order on disk; other files are not images of the sequence.
  for (const char* name : {"1305031102.211214.png", "1305031102.175304.png", "1305031102.243211.png"})
    write_image(dir / "rgb" / name);
  write_text(dir / "rgb" / "notes.txt", "not an image");
  write_image(dir / "rgb" / "1305031102.3.jpg");
  auto h = make_stage(stamped_yaml("{folder: rgb, timestamps: from_names, timestamp_unit: s}"), dir.path());
  EXPECT_EQ(run_all(h), 3);
  EXPECT_EQ(stamps_of(h.outputs("image")),
            (std::vector<std::int64_t>{1305031102175304000, 1305031102211214000, 1305031102243211000}));
  EXPECT_EQ(sources_of(h), (std::vector<std::string>{(dir / "rgb/1305031102.175304.png").string(),
                                                     (dir / "rgb/1305031102.211214.png").string(),
                                                     (dir / "rgb/1305031102.243211.png").string()}));
  auto jpg = make_stage(stamped_yaml("{folder: rgb, timestamps: from_names, timestamp_unit: s, extension: jpg}"),
                        dir.path());
  EXPECT_EQ(run_all(jpg), 1);
  EXPECT_EQ(stamps_of(jpg.outputs("image")), (std::vector<std::int64_t>{1305031102300000000}));
}

TEST(StampedImages, CsvColumnsUnitAndHeaderAreParameters) {
  ScratchDir dir;
  write_image(dir / "img/a.png", 1);
  write_image(dir / "img/b.png", 2);
  write_image(dir / "img/c.png", 3);
  // A header without '#', the timestamp in milliseconds in column 2, an extra column ignored.
  write_text(dir / "times.csv", "frame,file,time_ms,exposure\n0,a.png,1000.5,3\n1,b.png,1033.25,3\r\n\n2,c.png,1066,3\n");
  auto h = make_stage(stamped_yaml("{folder: img, csv: times.csv, header_lines: 1, timestamp_column: 2, "
                                   "file_column: 1, timestamp_unit: ms, color: unchanged}"),
                      dir.path());
  EXPECT_EQ(run_all(h), 3);
  EXPECT_EQ(stamps_of(h.outputs("image")), (std::vector<std::int64_t>{1000500000, 1033250000, 1066000000}));
  EXPECT_EQ(h.outputs_as<Image>("image")[2]->mat.at<std::uint8_t>(0, 0), 3);
  // A blank-separated list (TUM's rgb.txt): names relative to the folder, seconds.
  write_text(dir / "rgb.txt", "# timestamp filename\n1.5 img/a.png\n2.5 img/c.png\n");
  auto tum = make_stage(stamped_yaml("{folder: ., csv: rgb.txt, timestamp_unit: s}"), dir.path());
  EXPECT_EQ(run_all(tum), 2);
  EXPECT_EQ(stamps_of(tum.outputs("image")), (std::vector<std::int64_t>{1500000000, 2500000000}));
  EXPECT_EQ(sources_of(tum), (std::vector<std::string>{(dir / "img/a.png").string(), (dir / "img/c.png").string()}));
}

TEST(StampedImages, StartAndLimitSelectImagesInTimeOrder) {
  ScratchDir dir;
  for (int t = 1; t <= 6; ++t) write_image(dir / "data" / (std::to_string(t * 100) + ".png"));
  auto h = make_stage(stamped_yaml("{folder: data, timestamps: from_names, start: 2, limit: 3}"), dir.path());
  EXPECT_EQ(run_all(h), 3);
  EXPECT_EQ(stamps_of(h.outputs("image")), (std::vector<std::int64_t>{300, 400, 500}));
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 3);
  auto past = make_stage(stamped_yaml("{folder: data, timestamps: from_names, start: 6}"), dir.path());
  EXPECT_NE(error_of([&] { past.run_frame(); }).find("start = 6 skips all 6 image(s) of '" + (dir / "data").string()),
            std::string::npos);
}

TEST(StampedImages, TimestampsMustStrictlyIncrease) {
  ScratchDir dir;
  write_image(dir / "data/a.png");
  write_image(dir / "data/b.png");
  write_text(dir / "repeat.csv", "#timestamp [ns],filename\n100,a.png\n100,b.png\n");
  auto repeat = make_stage(stamped_yaml("{folder: data, csv: repeat.csv}"), dir.path());
  std::string message = error_of([&] { repeat.run_frame(); });
  EXPECT_NE(message.find((dir / "repeat.csv").string() + ":3: timestamp 0.000000100 s repeats that of line 2"),
            std::string::npos)
      << message;
  write_text(dir / "before.csv", "200,a.png\n100,b.png\n");
  auto before = make_stage(stamped_yaml("{folder: data, csv: before.csv}"), dir.path());
  message = error_of([&] { before.run_frame(); });
  EXPECT_NE(message.find((dir / "before.csv").string() + ":2: timestamp 0.000000100 s is before that of line 1"),
            std::string::npos)
      << message;
  // Two names of one timestamp: both files named.
  write_image(dir / "names/1.5.png");
  write_image(dir / "names/1.50.png");
  write_image(dir / "names/2.png");
  auto names = make_stage(stamped_yaml("{folder: names, timestamps: from_names, timestamp_unit: s}"), dir.path());
  message = error_of([&] { names.run_frame(); });
  EXPECT_NE(message.find("'" + (dir / "names/1.5.png").string() + "' and '" + (dir / "names/1.50.png").string() +
                         "' name one timestamp, 1.500000000 s"),
            std::string::npos)
      << message;
}

TEST(StampedImages, MalformedRowsAndMissingImagesNameFileAndLine) {
  ScratchDir dir;
  write_image(dir / "data/100.png");
  for (const auto& [rows, expected] : std::vector<std::pair<std::string, std::string>>{
           {"100,100.png\nabc,100.png\n", ":2: timestamp 'abc' (column 0) is not a number of ns"},
           {"100,100.png\n200\n", ":2: the row has 1 field(s), the file name is in column 1"},
           {"100,100.png\n200,\n", ":2: the file name is empty"},
           {"100,100.png\n1e30,100.png\n", ":2: timestamp '1e30' (column 0) is not a number of ns that fits"},
           {"#timestamp [ns],filename\n100,100.png\n200,200.png\n",
            ":3: the listed file '" + (dir / "data/200.png").string() + "' does not exist"}}) {
    SCOPED_TRACE(rows);
    write_text(dir / "data.csv", rows);
    auto h = make_stage(stamped_yaml("{folder: data, csv: data.csv}"), dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find((dir / "data.csv").string() + expected), std::string::npos) << message;
  }
  // A file name that is no timestamp, and an image that does not decode.
  write_image(dir / "names/100.png");
  write_image(dir / "names/thumbnail.png");
  auto names = make_stage(stamped_yaml("{folder: names, timestamps: from_names}"), dir.path());
  std::string message = error_of([&] { names.run_frame(); });
  EXPECT_NE(message.find("'" + (dir / "names/thumbnail.png").string() + "': the file name 'thumbnail' is no timestamp in ns"),
            std::string::npos)
      << message;
  fs::remove(dir / "names/thumbnail.png");
  write_text(dir / "names/200.png", "not a png");
  auto broken = make_stage(stamped_yaml("{folder: names, timestamps: from_names}"), dir.path());
  EXPECT_TRUE(broken.run_frame());
  message = error_of([&] { broken.run_frame(); });
  EXPECT_NE(message.find("frame 1: '" + (dir / "names/200.png").string() + "' is not a readable image"),
            std::string::npos)
      << message;
}

TEST(StampedImages, AnEmptySourceIsAnErrorUnlessAllowed) {
  ScratchDir dir;
  fs::create_directories(dir / "data");
  write_text(dir / "data/readme.txt", "no images here");
  write_text(dir / "empty.csv", "#timestamp [ns],filename\n");
  for (const auto& [params, expected] : std::vector<std::pair<std::string, std::string>>{
           {"folder: data, csv: empty.csv", "'" + (dir / "empty.csv").string() + "' lists no image"},
           {"folder: data, timestamps: from_names", "'" + (dir / "data").string() + "' holds no *.png file"}}) {
    SCOPED_TRACE(params);
    auto h = make_stage(stamped_yaml("{" + params + "}"), dir.path());
    const std::string message = error_of([&] { h.run_frame(); });
    EXPECT_NE(message.find(expected + "; set allow_empty: true"), std::string::npos) << message;
    auto allowed = make_stage(stamped_yaml("{" + params + ", allow_empty: true}"), dir.path());
    EXPECT_FALSE(allowed.run_frame());
    allowed.close();
    EXPECT_EQ(allowed.metrics().values.at("frames_count"), 0);
  }
}

TEST(StampedImages, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  fs::create_directories(dir / "data");
  write_text(dir / "data.csv", "100,100.png\n");
  for (const auto& [params, expected] : std::vector<std::pair<std::string, std::string>>{
           {"{folder: data}", "timestamps: csv needs `csv`"},
           {"{folder: data, timestamps: from_names, csv: data.csv}", "timestamps: from_names reads no list"},
           {"{folder: data, csv: data.csv, file_column: 0}", "cannot share column 0"},
           {"{folder: data, csv: data.csv, extension: jpg}", "extension selects files with timestamps: from_names"},
           {"{folder: data, timestamps: from_names, header_lines: 1}", "header_lines describes the csv"},
           {"{folder: data, timestamps: from_names, timestamp_column: 2}", "timestamp_column describes the csv"},
           {"{folder: data, timestamps: from_names, extension: .png}", "without its dot"},
           {"{folder: data, timestamps: names}", "timestamps"},
           {"{folder: data, csv: data.csv, timestamp_unit: sec}", "timestamp_unit"},
           {"{folder: data, csv: data.csv, color: grey}", "color"},
           {"{folder: data, csv: data.csv, limit: -1}", "limit"},
           {"{csv: data.csv}", "folder"}}) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build's compiler) cannot capture a structured binding.
    const std::string message = error_of([&, &params = params] { make_stage(stamped_yaml(params), dir.path()); });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
  }
  // Missing files: `visionpipe validate` names them; a stage built without it, at open.
  auto no_csv = make_stage(stamped_yaml("{folder: data, csv: missing.csv}"), dir.path());
  EXPECT_NE(error_of([&] { no_csv.run_frame(); }).find("'" + (dir / "missing.csv").string() + "' does not exist"),
            std::string::npos);
  auto no_folder = make_stage(stamped_yaml("{folder: nowhere, csv: data.csv}"), dir.path());
  EXPECT_NE(error_of([&] { no_folder.run_frame(); })
                .find("the images' folder '" + (dir / "nowhere").string() + "' does not exist or is not a folder"),
            std::string::npos);
}

}  // namespace
