// io.labelled_images and io.labelled_image_writer through the one-stage harness: crop folders,
// YOLO frames, list files, the held-back split (disjoint, stratified, reproducible, independent of
// where the set lives), the round trip through the writer, and every error a user can cause.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;

// A w x h BGR PNG whose every pixel is (value, 0, 0): the value identifies the file after reading.
void write_marker(const fs::path& file, int value, int w = 8, int h = 8) {
  fs::create_directories(file.parent_path());
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(h, w, CV_8UC3, cv::Scalar(value, 0, 0))));
}

std::string source_yaml(const std::string& params) { return "stage: io.labelled_images\nparams: " + params + "\n"; }

struct Read {
  std::vector<std::string> cameras;  // file stems, in emission order
  std::vector<Detections> truths;
  visionpipe::Metrics metrics;
};

Read read_all(const std::string& params, const fs::path& dir) {
  auto h = make_stage(source_yaml(params), dir);
  for (int i = 0; i < 10000 && h.run_frame(); ++i) {
  }
  Read r;
  const auto images = h.outputs_as<Image>("image");
  const auto truths = h.outputs_as<Detections>("truth");
  EXPECT_EQ(images.size(), truths.size());
  for (size_t i = 0; i < images.size(); ++i) {
    r.cameras.push_back(images[i]->camera);
    r.truths.push_back(*truths[i]);
    EXPECT_EQ(images[i]->mat.type(), CV_8UC3);
    EXPECT_EQ(truths[i]->camera, images[i]->camera);
    EXPECT_EQ(truths[i]->image_size, images[i]->mat.size());
  }
  h.close();
  r.metrics = h.metrics();
  return r;
}

// A crop set: pos/p<i>.png (i < positives), neg/n<i>.png, plus a file that is not an image.
void make_crops(const fs::path& root, int positives, int negatives) {
  // cv::format, not "p" + std::to_string(i): the concatenation trips GCC 12's false -Wrestrict.
  for (int i = 0; i < positives; ++i) write_marker(root / "pos" / cv::format("p%d.png", i), i);
  for (int i = 0; i < negatives; ++i) write_marker(root / "neg" / cv::format("n%d.png", i), i);
  write_text(root / "pos" / "README.txt", "not an image: ignored");
}

TEST(LabelledImages, CropFoldersGiveWholeImageBoxesForPositivesAndNoneForNegatives) {
  ScratchDir dir;
  make_crops(dir.path(), 3, 2);
  write_marker(dir / "pos" / "p10.png", 10, 12, 6);
  const Read r = read_all("{positives: pos, negatives: neg, crop_label_name: ball}", dir.path());
  // Positives first, then negatives, each in natural order (p10 after p2).
  EXPECT_EQ(r.cameras, (std::vector<std::string>{"p0", "p1", "p2", "p10", "n0", "n1"}));
  ASSERT_EQ(r.truths.size(), 6u);
  ASSERT_EQ(r.truths[3].items.size(), 1u);
  EXPECT_EQ(r.truths[3].items[0].box, cv::Rect2d(0, 0, 12, 6));
  EXPECT_EQ(r.truths[3].items[0].label, 0);
  EXPECT_EQ(r.truths[3].items[0].label_name, "ball");
  EXPECT_TRUE(r.truths[4].items.empty());
  EXPECT_DOUBLE_EQ(r.metrics.values.at("positives_count"), 4);
  EXPECT_DOUBLE_EQ(r.metrics.values.at("negatives_count"), 2);
  EXPECT_DOUBLE_EQ(r.metrics.values.at("frames_count"), 6);
}

TEST(LabelledImages, CropLabelDefaultsToTheFirstNameOrObject) {
  ScratchDir dir;
  make_crops(dir.path(), 1, 0);
  EXPECT_EQ(read_all("{positives: pos}", dir.path()).truths.at(0).items.at(0).label_name, "object");
  write_text(dir / "obj.names", "ball\nrobot\n");
  EXPECT_EQ(read_all("{positives: pos, names: obj.names}", dir.path()).truths.at(0).items.at(0).label_name, "ball");
}

// 100 x 50 frames: "0 0.5 0.5 0.2 0.4" is the box (40, 15) 20 x 20 px.
TEST(LabelledImages, YoloFramesGiveBoxesInPixelsWithNamesAndClassFilter) {
  ScratchDir dir;
  write_marker(dir / "frames" / "a.png", 1, 100, 50);
  write_text(dir / "frames" / "a.txt", "0 0.5 0.5 0.2 0.4\n1 0.1 0.2 0.2 0.4\n\n");
  write_marker(dir / "frames" / "sub" / "b.jpg", 2, 100, 50);
  write_text(dir / "frames" / "sub" / "b.txt", "");  // labelled, no objects
  write_text(dir / "obj.names", "ball\nrobot\n");
  Read r = read_all("{frames: frames, recursive: true, names: obj.names}", dir.path());
  EXPECT_EQ(r.cameras, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(r.truths[0].items.size(), 2u);
  const Detection& ball = r.truths[0].items[0];
  EXPECT_NEAR(ball.box.x, 40, 1e-9);
  EXPECT_NEAR(ball.box.y, 15, 1e-9);
  EXPECT_NEAR(ball.box.width, 20, 1e-9);
  EXPECT_NEAR(ball.box.height, 20, 1e-9);
  EXPECT_EQ(ball.label_name, "ball");
  EXPECT_EQ(r.truths[0].items[1].label, 1);
  EXPECT_EQ(r.truths[0].items[1].label_name, "robot");
  EXPECT_TRUE(r.truths[1].items.empty());
  EXPECT_DOUBLE_EQ(r.metrics.values.at("objects_count"), 2);

  r = read_all("{frames: frames, recursive: true, classes: [1]}", dir.path());
  ASSERT_EQ(r.truths[0].items.size(), 1u);
  EXPECT_EQ(r.truths[0].items[0].label, 1);
  EXPECT_EQ(r.truths[0].items[0].label_name, "1");  // no names file: the id
  // Not recursive: only a.png.
  EXPECT_EQ(read_all("{frames: frames}", dir.path()).cameras, (std::vector<std::string>{"a"}));
}

TEST(LabelledImages, MissingLabelFileIsAnErrorUnlessSkippedOrEmpty) {
  ScratchDir dir;
  write_marker(dir / "f" / "a.png", 1);
  write_text(dir / "f" / "a.txt", "0 0.5 0.5 0.5 0.5\n");
  write_marker(dir / "f" / "b.png", 2);
  const std::string message = error_of([&] { read_all("{frames: f}", dir.path()); });
  EXPECT_NE(message.find("b.png' has no label file"), std::string::npos) << message;
  EXPECT_NE(message.find("missing_labels"), std::string::npos) << message;
  Read skipped = read_all("{frames: f, missing_labels: skip}", dir.path());
  EXPECT_EQ(skipped.cameras, (std::vector<std::string>{"a"}));
  EXPECT_DOUBLE_EQ(skipped.metrics.values.at("skipped_unlabelled_count"), 1);
  Read empty = read_all("{frames: f, missing_labels: empty}", dir.path());
  EXPECT_EQ(empty.cameras, (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(empty.truths[1].items.empty());
}

TEST(LabelledImages, MalformedLabelLinesNameFileAndLine) {
  ScratchDir dir;
  write_marker(dir / "f" / "a.png", 1);
  write_text(dir / "names", "ball\nrobot\n");
  const struct {
    const char* label;
    const char* expected;
  } cases[] = {
      {"0 0.5 0.5 0.5 0.5\n0 0.5 0.5 0.5\n", "a.txt:2: expected 'class cx cy w h' (5 fields), got 4"},
      {"x 0.5 0.5 0.5 0.5\n", "a.txt:1: class 'x' is not an integer"},
      {"0 0.5 zero 0.5 0.5\n", "a.txt:1: cy 'zero' is not a number"},
      {"0 1.5 0.5 0.5 0.5\n", "a.txt:1: cx = 1.5 is outside [0, 1]"},
      {"0 0.5 0.5 0 0.5\n", "a.txt:1: w = 0 is outside (0, 1]"},
      {"\n\n2 0.5 0.5 0.5 0.5\n", "a.txt:3: class 2 is out of range [0, 1] of the names file"},
      {"-1 0.5 0.5 0.5 0.5\n", "a.txt:1: class -1 is out of range"},
  };
  for (const auto& c : cases) {
    write_text(dir / "f" / "a.txt", c.label);
    const std::string message = error_of([&] { read_all("{frames: f, names: names}", dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.label << " -> " << message;
  }
  const std::string message = error_of([&] { read_all("{frames: f, names: names, classes: [4]}", dir.path()); });
  EXPECT_NE(message.find("`classes`: class 4 is out of range [0, 1]"), std::string::npos) << message;
}

TEST(LabelledImages, ListFileMixesCropsAndFramesRelativeToItsFolder) {
  ScratchDir dir;
  write_marker(dir / "set" / "x" / "p.png", 1);
  write_marker(dir / "set" / "n.png", 2);
  write_marker(dir / "set" / "f.png", 3, 10, 10);
  write_text(dir / "set" / "f.txt", "0 0.5 0.5 1 1\n");
  write_text(dir / "set" / "list.txt", "# a comment\nx/p.png positive\n\nn.png negative\nf.png\n");
  const Read r = read_all("{list: set/list.txt}", dir.path());
  EXPECT_EQ(r.cameras, (std::vector<std::string>{"p", "n", "f"}));
  EXPECT_EQ(r.truths[0].items.size(), 1u);
  EXPECT_TRUE(r.truths[1].items.empty());
  ASSERT_EQ(r.truths[2].items.size(), 1u);
  EXPECT_EQ(r.truths[2].items[0].box, cv::Rect2d(0, 0, 10, 10));

  write_text(dir / "set" / "list.txt", "x/p.png positive\nn.png maybe\n");
  std::string message = error_of([&] { read_all("{list: set/list.txt}", dir.path()); });
  EXPECT_NE(message.find("list.txt:2: unknown tag 'maybe'"), std::string::npos) << message;
  write_text(dir / "set" / "list.txt", "x/p.png positive\n\ngone.png negative\n");
  message = error_of([&] { read_all("{list: set/list.txt}", dir.path()); });
  EXPECT_NE(message.find("list.txt:3: '"), std::string::npos) << message;
  EXPECT_NE(message.find("gone.png' does not exist"), std::string::npos) << message;
  write_text(dir / "set" / "list.txt", "# nothing\n");
  message = error_of([&] { read_all("{list: set/list.txt}", dir.path()); });
  EXPECT_NE(message.find("names no image"), std::string::npos) << message;
}

std::set<std::string> names_of(const Read& r) { return {r.cameras.begin(), r.cameras.end()}; }

TEST(LabelledImages, SplitIsDisjointStratifiedAndReproducible) {
  ScratchDir dir;
  make_crops(dir / "a", 40, 20);
  const std::string crops = "positives: a/pos, negatives: a/neg, split_fraction: 0.25";
  const Read test = read_all("{" + crops + ", split_part: test}", dir.path());
  const Read train = read_all("{" + crops + ", split_part: train}", dir.path());
  const Read all = read_all("{" + crops + "}", dir.path());
  // round(0.25 * 40) = 10 positives and round(0.25 * 20) = 5 negatives held back.
  EXPECT_DOUBLE_EQ(test.metrics.values.at("positives_count"), 10);
  EXPECT_DOUBLE_EQ(test.metrics.values.at("negatives_count"), 5);
  EXPECT_DOUBLE_EQ(train.metrics.values.at("positives_count"), 30);
  EXPECT_DOUBLE_EQ(train.metrics.values.at("negatives_count"), 15);
  EXPECT_DOUBLE_EQ(test.metrics.values.at("available_count"), 60);
  const auto test_names = names_of(test), train_names = names_of(train);
  std::vector<std::string> common;
  std::set_intersection(test_names.begin(), test_names.end(), train_names.begin(), train_names.end(),
                        std::back_inserter(common));
  EXPECT_TRUE(common.empty()) << "in both parts: " << common.front();
  std::set<std::string> both = test_names;
  both.insert(train_names.begin(), train_names.end());
  EXPECT_EQ(both, names_of(all));
  EXPECT_EQ(all.cameras.size(), 60u);
  // Same seed: the same part; another seed: another part of the same size.
  EXPECT_EQ(read_all("{" + crops + ", split_part: test}", dir.path()).cameras, test.cameras);
  const Read other = read_all("{" + crops + ", split_part: test, split_seed: 99}", dir.path());
  EXPECT_EQ(other.cameras.size(), 15u);
  EXPECT_NE(names_of(other), test_names);
  // The same set stored elsewhere splits the same way: the hash sees paths relative to the folder.
  make_crops(dir / "elsewhere" / "copy", 40, 20);
  const Read moved = read_all("{positives: elsewhere/copy/pos, negatives: elsewhere/copy/neg, split_fraction: 0.25, "
                              "split_part: test}",
                              dir.path());
  EXPECT_EQ(moved.cameras, test.cameras);
}

// 12 source frames, each with 2 positive and 3 negative crops (like the ball set's pos.csv and
// neg.csv): with `groups` the crops of one frame all land in the same part. 25 % of 12 frames = 3
// test frames = 6 positives + 9 negatives.
TEST(LabelledImages, GroupsKeepTheCropsOfOneSourceTogether) {
  ScratchDir dir;
  std::string pos_csv = "crop,source_image\n", neg_csv = "crop,source_image,x0\n";
  for (int frame = 0; frame < 12; ++frame) {
    for (int k = 0; k < 2; ++k) {
      const std::string name = cv::format("pos/p%d_%d.png", frame, k);
      write_marker(dir / name, frame);
      pos_csv += name + cv::format(",images/f%d.jpg\n", frame);
    }
    for (int k = 0; k < 3; ++k) {
      const std::string name = cv::format("neg/n%d_%d.png", frame, k);
      write_marker(dir / name, frame);
      neg_csv += name + cv::format(",images/f%d.jpg,7\n", frame);
    }
  }
  write_text(dir / "pos.csv", pos_csv);
  write_text(dir / "neg.csv", neg_csv);
  const std::string crops = "positives: pos, negatives: neg, split_fraction: 0.25, groups: [pos.csv, neg.csv]";
  const Read test = read_all("{" + crops + ", split_part: test}", dir.path());
  const Read train = read_all("{" + crops + ", split_part: train}", dir.path());
  EXPECT_DOUBLE_EQ(test.metrics.values.at("positives_count"), 6);
  EXPECT_DOUBLE_EQ(test.metrics.values.at("negatives_count"), 9);
  EXPECT_DOUBLE_EQ(train.metrics.values.at("positives_count") + train.metrics.values.at("negatives_count"), 45);
  // The source frame of a crop is the number after p / n: no frame on both sides.
  const auto frames_of = [](const Read& r) {
    std::set<std::string> frames;
    for (const auto& c : r.cameras) frames.insert(c.substr(1, c.find('_') - 1));
    return frames;
  };
  const auto test_frames = frames_of(test), train_frames = frames_of(train);
  EXPECT_EQ(test_frames.size(), 3u);
  for (const auto& f : test_frames) EXPECT_EQ(train_frames.count(f), 0u) << "frame " << f << " on both sides";

  write_text(dir / "neg.csv", "crop,source_image\nneg/n0_0.png\n");
  std::string message = error_of([&] { read_all("{" + crops + "}", dir.path()); });
  EXPECT_NE(message.find("neg.csv:2: expected 'image,group,...'"), std::string::npos) << message;
  write_text(dir / "neg.csv", "crop,source_image\n");
  message = error_of([&] { read_all("{" + crops + "}", dir.path()); });
  EXPECT_NE(message.find("n0_0.png' is in none of the group files"), std::string::npos) << message;
}

TEST(LabelledImages, ShuffleIsASeededPermutation) {
  ScratchDir dir;
  make_crops(dir.path(), 10, 10);
  const Read plain = read_all("{positives: pos, negatives: neg}", dir.path());
  const Read shuffled = read_all("{positives: pos, negatives: neg, shuffle: true, shuffle_seed: 3}", dir.path());
  EXPECT_NE(shuffled.cameras, plain.cameras);
  EXPECT_EQ(names_of(shuffled), names_of(plain));
  EXPECT_EQ(read_all("{positives: pos, negatives: neg, shuffle: true, shuffle_seed: 3}", dir.path()).cameras,
            shuffled.cameras);
  EXPECT_NE(read_all("{positives: pos, negatives: neg, shuffle: true, shuffle_seed: 4}", dir.path()).cameras,
            shuffled.cameras);
}

TEST(LabelledImages, FolderErrors) {
  ScratchDir dir;
  fs::create_directories(dir / "empty");
  write_text(dir / "empty" / "notes.txt", "no image here");
  std::string message = error_of([&] { read_all("{positives: empty}", dir.path()); });
  EXPECT_NE(message.find("`positives`: folder '"), std::string::npos) << message;
  EXPECT_NE(message.find("holds no image"), std::string::npos) << message;
  message = error_of([&] { read_all("{negatives: nowhere}", dir.path()); });
  EXPECT_NE(message.find("nowhere' does not exist"), std::string::npos) << message;
  write_text(dir / "file.png", "x");
  message = error_of([&] { read_all("{frames: file.png}", dir.path()); });
  EXPECT_NE(message.find("is not a folder"), std::string::npos) << message;
}

TEST(LabelledImages, UnreadableImageNamesFileAndFrame) {
  ScratchDir dir;
  write_marker(dir / "pos" / "a.png", 1);
  write_text(dir / "pos" / "b.png", "not a png");
  auto h = make_stage(source_yaml("{positives: pos}"), dir.path());
  EXPECT_TRUE(h.run_frame());
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1: '"), std::string::npos) << message;
  EXPECT_NE(message.find("b.png' is not a readable image"), std::string::npos) << message;
}

TEST(LabelledImages, BadParametersAreRefusedAtValidation) {
  ScratchDir dir;
  const struct {
    const char* params;
    const char* expected;
  } cases[] = {
      {"{}", "set crop folders"},
      {"{positives: a, frames: b}", "set only one of"},
      {"{frames: a, list: b}", "set only one of"},
      {"{positives: a, split_part: test}", "split_part: test needs split_fraction > 0"},
      {"{positives: a, split_part: train, split_fraction: 1}", "split_part: train needs split_fraction < 1"},
      {"{positives: a, split_fraction: 1.5}", "split_fraction"},
      {"{frames: a, classes: [-1]}", "classes"},
      {"{frames: a, missing_labels: ignore}", "missing_labels"},
  };
  for (const auto& c : cases) {
    const std::string message = error_of([&] { make_stage(source_yaml(c.params), dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << c.params << " -> " << message;
  }
}

TEST(LabelledImages, EmptyPartIsAnError) {
  ScratchDir dir;
  make_crops(dir.path(), 2, 0);
  // round(0.1 * 2) = 0 test images.
  const std::string message =
      error_of([&] { read_all("{positives: pos, split_fraction: 0.1, split_part: test}", dir.path()); });
  EXPECT_NE(message.find("the test part of the 2 positives is empty"), std::string::npos) << message;
}

// --- io.labelled_image_writer ----------------------------------------------------------------

std::string writer_yaml(const std::string& params) {
  return "stage: io.labelled_image_writer\nparams: " + params + "\n";
}

Detections boxes(std::vector<Detection> items) {
  Detections d;
  d.items = std::move(items);
  return d;
}

TEST(LabelledImageWriter, FramesRoundTripThroughTheReader) {
  ScratchDir dir;
  {
    auto w = make_stage(writer_yaml("{directory: set, names: [ball, robot]}"), dir.path());
    w.push("image", Image{cv::Mat(50, 100, CV_8UC3, cv::Scalar(1, 2, 3)), "cam"});
    w.push("truth", boxes({{cv::Rect2d(40, 15, 20, 20), 0.9, 0, "ball"}, {cv::Rect2d(90, 40, 20, 20), 1, 1, "robot"}}));
    w.run_frame();
    w.push("image", Image{cv::Mat(50, 100, CV_8UC3, cv::Scalar(4, 5, 6)), "cam"});
    w.push("truth", boxes({{cv::Rect2d(-30, 0, 10, 10), 1, 0, "ball"}}));  // wholly outside: dropped
    w.run_frame();
    w.close();
    const auto m = w.metrics().values;
    EXPECT_DOUBLE_EQ(m.at("images_written_count"), 2);
    EXPECT_DOUBLE_EQ(m.at("boxes_written_count"), 2);
    EXPECT_DOUBLE_EQ(m.at("boxes_clipped_count"), 1);  // the robot box, cut at x = 100 and y = 50
    EXPECT_DOUBLE_EQ(m.at("boxes_dropped_count"), 1);
  }
  EXPECT_EQ(entries(dir / "set"),
            (std::vector<std::string>{"000000.png", "000000.txt", "000001.png", "000001.txt", "list.txt", "obj.names"}));
  EXPECT_EQ(read_text(dir / "set" / "obj.names"), "ball\nrobot\n");
  EXPECT_EQ(read_text(dir / "set" / "000001.txt"), "");
  for (const std::string params : {"{frames: set, names: set/obj.names}", "{list: set/list.txt, names: set/obj.names}"}) {
    const Read r = read_all(params, dir.path());
    ASSERT_EQ(r.truths.size(), 2u) << params;
    ASSERT_EQ(r.truths[0].items.size(), 2u) << params;
    const Detection& ball = r.truths[0].items[0];
    EXPECT_NEAR(ball.box.x, 40, 1e-6);
    EXPECT_NEAR(ball.box.y, 15, 1e-6);
    EXPECT_NEAR(ball.box.width, 20, 1e-6);
    EXPECT_NEAR(ball.box.height, 20, 1e-6);
    EXPECT_EQ(ball.label_name, "ball");
    const Detection& robot = r.truths[0].items[1];
    EXPECT_NEAR(robot.box.width, 10, 1e-6);
    EXPECT_NEAR(robot.box.height, 10, 1e-6);
    EXPECT_EQ(robot.label_name, "robot");
    EXPECT_TRUE(r.truths[1].items.empty());
  }
}

TEST(LabelledImageWriter, CropsGoToPosAndNegAndReadBack) {
  ScratchDir dir;
  {
    auto w = make_stage(writer_yaml("{directory: crops, layout: crops, filename: \"{camera}_{index}.png\"}"), dir.path());
    for (int i = 0; i < 5; ++i) {
      w.push("image", Image{cv::Mat(16, 16, CV_8UC3, cv::Scalar(i, 0, 0)), "c"});
      w.push("truth", i % 2 == 0 ? boxes({{cv::Rect2d(0, 0, 16, 16), 1, 0, "x"}}) : boxes({}));
      w.run_frame();
    }
    w.close();
    EXPECT_DOUBLE_EQ(w.metrics().values.at("positives_written_count"), 3);
    EXPECT_DOUBLE_EQ(w.metrics().values.at("negatives_written_count"), 2);
  }
  EXPECT_EQ(entries(dir / "crops" / "pos"), (std::vector<std::string>{"c_0.png", "c_2.png", "c_4.png"}));
  EXPECT_EQ(entries(dir / "crops" / "neg"), (std::vector<std::string>{"c_1.png", "c_3.png"}));
  EXPECT_EQ(read_text(dir / "crops" / "list.txt"),
            "pos/c_0.png positive\nneg/c_1.png negative\npos/c_2.png positive\nneg/c_3.png negative\npos/c_4.png positive\n");
  const Read r = read_all("{list: crops/list.txt}", dir.path());
  EXPECT_EQ(r.cameras, (std::vector<std::string>{"c_0", "c_2", "c_4", "c_1", "c_3"}));
  EXPECT_DOUBLE_EQ(r.metrics.values.at("positives_count"), 3);
}

TEST(LabelledImageWriter, RefusesWhatASetCannotHold) {
  ScratchDir dir;
  auto w = make_stage(writer_yaml("{directory: set, names: [ball]}"), dir.path());
  w.push("image", Image{cv::Mat(4, 4, CV_16UC1, cv::Scalar(1)), "c"});
  w.push("truth", boxes({}));
  std::string message = error_of([&] { w.run_frame(); });
  EXPECT_NE(message.find("frame 0: cannot write '"), std::string::npos) << message;
  EXPECT_NE(message.find("8-bit images"), std::string::npos) << message;
  w.push("image", Image{cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), "c"});
  w.push("truth", boxes({{cv::Rect2d(0, 0, 2, 2), 1, 1, "robot"}}));
  message = error_of([&] { w.run_frame(); });
  EXPECT_NE(message.find("frame 1: truth box 0 has label 1, outside [0, 0] of `names`"), std::string::npos) << message;
  w.close();
  // Nothing half-written: no image, no label, no temporary file; only the (empty) list and names.
  EXPECT_EQ(entries(dir / "set"), (std::vector<std::string>{"list.txt", "obj.names"}));
  message = error_of([&] { make_stage(writer_yaml("{filename: plain.png}"), dir.path()); });
  EXPECT_NE(message.find("must contain {index}"), std::string::npos) << message;
}

}  // namespace
