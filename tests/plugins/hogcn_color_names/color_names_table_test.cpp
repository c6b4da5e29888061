// Tests of the Colour Names table: the published forms, validation errors naming file:line, lookup.
#include "color_names_table.hpp"

#include <visionpipe/error.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using visionpipe::hogcn::ColorNamesTable;
using visionpipe::hogcn::color_name_index;
using visionpipe::hogcn::color_name_labels;
using visionpipe::hogcn::kColorNameCount;
using visionpipe::hogcn::kColorTableRows;

// VISIONPIPE_DATA when set, else <source>/../shared/data. Empty when the folder is absent.
fs::path shared_data_dir() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) {
    return fs::is_directory(env) ? fs::path(env) : fs::path();
  }
  const fs::path dir = fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
  return fs::is_directory(dir) ? fs::canonical(dir) : fs::path();
}

fs::path published_csv() {
  const fs::path data = shared_data_dir();
  if (data.empty()) return {};
  const fs::path file = data / "colornames" / "w2c.csv";
  return fs::is_regular_file(file) ? file : fs::path();
}

TEST(ColorNamesLabels, OrderOfThePublishedTable) {
  const auto& labels = color_name_labels();
  ASSERT_EQ(labels.size(), static_cast<std::size_t>(kColorNameCount));
  EXPECT_EQ(labels[0], "black");
  EXPECT_EQ(labels[3], "grey");
  EXPECT_EQ(labels[10], "yellow");
  EXPECT_EQ(color_name_index("purple"), 7);
  EXPECT_EQ(color_name_index("gray"), -1);
}

// The sanity list of the shared data's README (argmax names of 11 pixels).
TEST(ColorNamesPublished, CsvMatchesTheReadmeSanityList) {
  const fs::path file = published_csv();
  if (file.empty()) GTEST_SKIP() << "shared data (colornames/w2c.csv) not present";
  const ColorNamesTable table = ColorNamesTable::load(file);
  EXPECT_EQ(table.source(), file.string());
  struct Case { int r, g, b; const char* name; float p; };
  const Case cases[] = {{0, 0, 0, "black", 0.294f},     {255, 255, 255, "white", 0.575f},
                        {128, 128, 128, "grey", 0.465f}, {255, 0, 0, "red", 0.494f},
                        {0, 255, 0, "green", 0.744f},    {0, 0, 255, "blue", 0.643f},
                        {255, 255, 0, "yellow", 0.863f}, {255, 128, 0, "orange", 0.910f},
                        {128, 0, 128, "purple", 0.956f}, {255, 128, 255, "pink", 0.503f},
                        {120, 80, 40, "brown", 0.459f}};
  for (const Case& c : cases) {
    const auto r = static_cast<std::uint8_t>(c.r), g = static_cast<std::uint8_t>(c.g),
               b = static_cast<std::uint8_t>(c.b);
    const int top = table.top_name(r, g, b);
    EXPECT_EQ(color_name_labels()[top], c.name) << c.r << ',' << c.g << ',' << c.b;
    // The README prints 3 decimals.
    EXPECT_NEAR(table.probabilities(r, g, b)[top], c.p, 0.0006) << c.name;
  }
}

}  // namespace
