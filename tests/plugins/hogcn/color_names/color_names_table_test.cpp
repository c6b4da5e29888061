// Tests of the Colour Names table (plugins/hogcn/color_names): the published text forms and their
// validation errors (each naming file:line), lookup indexing, the embedded derived table, and the
// derivation (reproducible byte for byte; agreement with the published table when it is present).
#include "color_names_table.hpp"
#include "derive_color_names.hpp"

#include <visionpipe/error.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace visionpipe::hogcn;
using ::testing::HasSubstr;

const fs::path kX11Colours = "/usr/share/X11/rgb.txt";

fs::path shipped_derived_csv() { return fs::path(VISIONPIPE_SOURCE_DIR) / "share" / "colornames" / "derived_w2c.csv"; }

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

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + '\n';
  return text;
}

std::string rgb_name(int r, int g, int b) {
  return std::to_string(r) + ',' + std::to_string(g) + ',' + std::to_string(b);
}

// A fresh folder per test for fixture files, removed afterwards.
class ColorNamesFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("vp_color_names_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = dir_ / name;
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

  // The message of the error that loading `file` throws ("" when it loads).
  static std::string load_error(const fs::path& file) {
    try {
      ColorNamesTable::load(file);
    } catch (const visionpipe::Error& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

// The shipped derived table's lines: a valid table to derive fixtures from, always present.
const std::vector<std::string>& derived_lines() {
  static const std::vector<std::string> lines = split_lines(read_text(shipped_derived_csv()));
  return lines;
}

// Row k of a table as text in whitespace form, 4 decimals as in the derived csv.
std::string probabilities_text(const ColorNamesTable& table, int row) {
  std::string text;
  char buffer[32];
  for (int c = 0; c < kColorNameCount; ++c) {
    std::snprintf(buffer, sizeof buffer, "%s%.4f", c ? " " : "", table.row(row)[c]);
    text += buffer;
  }
  return text;
}

void expect_same_rows(const ColorNamesTable& a, const ColorNamesTable& b, double tolerance) {
  for (int row = 0; row < kColorTableRows; ++row) {
    for (int c = 0; c < kColorNameCount; ++c) {
      ASSERT_NEAR(a.row(row)[c], b.row(row)[c], tolerance) << "row " << row << " name " << c;
    }
  }
}

TEST(ColorNamesLabels, OrderOfThePublishedTable) {
  const auto& labels = color_name_labels();
  ASSERT_EQ(labels.size(), static_cast<std::size_t>(kColorNameCount));
  const char* expected[] = {"black", "blue", "brown", "grey", "green", "orange",
                            "pink",  "purple", "red", "white", "yellow"};
  for (int c = 0; c < kColorNameCount; ++c) {
    EXPECT_EQ(labels[c], expected[c]);
    EXPECT_EQ(color_name_index(expected[c]), c);
  }
  EXPECT_EQ(color_name_index("gray"), -1);
}

TEST(ColorNamesLookup, RowIndexIsRFastestThenGThenB) {
  EXPECT_EQ(color_table_row(0, 0, 0), 0);
  EXPECT_EQ(color_table_row(7, 7, 7), 0);
  EXPECT_EQ(color_table_row(8, 0, 0), 1);
  EXPECT_EQ(color_table_row(255, 0, 0), 31);
  EXPECT_EQ(color_table_row(0, 8, 0), 32);
  EXPECT_EQ(color_table_row(0, 0, 8), 1024);
  EXPECT_EQ(color_table_row(128, 128, 128), 16912);
  EXPECT_EQ(color_table_row(255, 255, 255), kColorTableRows - 1);
  const ColorNamesTable& table = ColorNamesTable::derived();
  EXPECT_EQ(table.probabilities(120, 80, 40), table.row(5455));
  EXPECT_EQ(table.top_name(120, 80, 40), table.top_name_of_row(5455));
}

// The published table's sanity list (the shared data's README: argmax names of 11 pixels).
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
    EXPECT_EQ(color_name_labels()[top], c.name) << rgb_name(c.r, c.g, c.b);
    // The README prints 3 decimals.
    EXPECT_NEAR(table.probabilities(r, g, b)[top], c.p, 0.0006) << c.name;
  }
}

// The w2c.txt text form "R G B p1..p11" in its R,G,B conventions, in a shuffled line order, and the
// 11-column whitespace form; each must give back the table it was written from.
TEST_F(ColorNamesFiles, TextFormsGiveBackTheTable) {
  const fs::path published = published_csv();
  const ColorNamesTable original =
      published.empty() ? ColorNamesTable::derived() : ColorNamesTable::load(published);
  // A fixed permutation of the rows: a multiplicative step coprime with 32768.
  std::vector<int> order(kColorTableRows);
  for (int k = 0; k < kColorTableRows; ++k) order[k] = static_cast<int>((static_cast<long>(k) * 12345 + 678) % kColorTableRows);

  struct Convention { const char* name; std::function<double(int bin)> value; };
  const Convention conventions[] = {
      {"bin centre", [](int bin) { return 8.0 * bin + 4; }},
      {"bin centre 3.5", [](int bin) { return 8.0 * bin + 3.5; }},
      {"lower edge", [](int bin) { return 8.0 * bin; }},
      {"0-based index", [](int bin) { return static_cast<double>(bin); }},
      {"1-based index", [](int bin) { return bin + 1.0; }},
  };
  for (const Convention& convention : conventions) {
    std::string text = "% R G B then black .. yellow\n";
    for (const int row : order) {
      std::ostringstream line;
      line << convention.value(row % 32) << ' ' << convention.value(row / 32 % 32) << '\t'
           << convention.value(row / 1024) << "  " << probabilities_text(original, row) << '\n';
      text += line.str();
    }
    const fs::path file = write(std::string("rgb_") + convention.name + ".txt", text);
    const ColorNamesTable loaded = ColorNamesTable::load(file);
    EXPECT_EQ(loaded.source(), file.string());
    SCOPED_TRACE(convention.name);
    expect_same_rows(original, loaded, 5.1e-5);  // printed with 4 decimals
  }

  std::string plain;
  for (int row = 0; row < kColorTableRows; ++row) plain += probabilities_text(original, row) + "\r\n";
  expect_same_rows(original, ColorNamesTable::load(write("plain.txt", plain)), 5.1e-5);
}

TEST_F(ColorNamesFiles, MissingOrUnreadableFileIsNamed) {
  const fs::path missing = dir_ / "nothing_here.csv";
  EXPECT_THAT(load_error(missing), HasSubstr(missing.string()));
  EXPECT_THAT(load_error(missing), HasSubstr("no such file"));
  EXPECT_THAT(load_error(dir_), HasSubstr("not a regular file"));
  const fs::path empty = write("empty.csv", "");
  EXPECT_THAT(load_error(empty), HasSubstr(empty.string() + ":0: no data rows"));
  const fs::path comments = write("comments.csv", "# nothing\n\n");
  EXPECT_THAT(load_error(comments), HasSubstr(comments.string() + ":2: no data rows"));
}

// Each case changes one line of a valid csv table; the error must name file:line and the fault.
TEST_F(ColorNamesFiles, EveryBadInputNamesFileAndLine) {
  const std::vector<std::string>& valid = derived_lines();
  ASSERT_EQ(valid.size(), static_cast<std::size_t>(kColorTableRows));
  EXPECT_EQ(load_error(write("valid.csv", join_lines(valid))), "");

  struct Case {
    const char* name;
    std::function<void(std::vector<std::string>&)> change;
    int line;  // 1-based line the error must name
    const char* message;
  };
  const Case cases[] = {
      {"one row short", [](auto& l) { l.pop_back(); }, kColorTableRows - 1, "ends after 32767 rows, expected 32768"},
      {"one row too many", [](auto& l) { l.push_back(l.back()); }, kColorTableRows + 1, "more than 32768 rows"},
      {"not a number", [](auto& l) { l[99] = "0.5,0.5,zero,0,0,0,0,0,0,0,0"; }, 100, "column 3: 'zero' is not a number"},
      {"trailing junk", [](auto& l) { l[9] = "0.5x,0.5,0,0,0,0,0,0,0,0,0"; }, 10, "column 1: '0.5x' is not a number"},
      {"empty field", [](auto& l) { l[9] = "0.5,,0.5,0,0,0,0,0,0,0,0"; }, 10, "column 2: '' is not a number"},
      {"not finite", [](auto& l) { l[4] = "nan,0.5,0.5,0,0,0,0,0,0,0,0"; }, 5, "column 1: 'nan' is not finite"},
      {"infinite", [](auto& l) { l[4] = "0,inf,0,0,0,0,0,0,0,0,0"; }, 5, "column 2: 'inf' is not finite"},
      {"negative", [](auto& l) { l[1234] = "0.6,0.5,0,0,0,0,0,0,0,0,-0.1"; }, 1235, "column 11 (yellow): probability -0.1 is negative"},
      {"sum too large", [](auto& l) { l[0] = "0.6,0.5,0,0,0,0,0,0,0,0,0"; }, 1, "probabilities sum to 1.1"},
      {"sum too small", [](auto& l) { l[0] = "0.99,0,0,0,0,0,0,0,0,0,0"; }, 1, "probabilities sum to 0.99"},
      {"ten columns", [](auto& l) { l[20] = "0.5,0.5,0,0,0,0,0,0,0,0"; }, 21, "expected 11 comma-separated probabilities (the form of the first data line), found 10"},
      {"twelve columns", [](auto& l) { l[20] += ",0"; }, 21, "found 12"},
      {"whitespace after csv", [](auto& l) { l[30] = "0.5 0.5 0 0 0 0 0 0 0 0 0"; }, 31, "found 1 fields"},
      {"unknown first-line form", [](auto& l) { l[0] = "0.5 0.5 0 0 0 0 0 0 0 0"; }, 1, "found 10 fields"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> lines = valid;
    c.change(lines);
    const fs::path file = write("bad.csv", join_lines(lines));
    const std::string error = load_error(file);
    EXPECT_THAT(error, HasSubstr(file.string() + ':' + std::to_string(c.line) + ':')) << c.name;
    EXPECT_THAT(error, HasSubstr(c.message)) << c.name;
  }
}

TEST_F(ColorNamesFiles, BadRgbColumnsNameFileAndLine) {
  const ColorNamesTable& table = ColorNamesTable::derived();
  std::vector<std::string> lines;
  for (int row = 0; row < kColorTableRows; ++row) {
    lines.push_back(std::to_string(8 * (row % 32) + 4) + ' ' + std::to_string(8 * (row / 32 % 32) + 4) + ' ' +
                    std::to_string(8 * (row / 1024) + 4) + ' ' + probabilities_text(table, row));
  }
  EXPECT_EQ(load_error(write("valid.txt", join_lines(lines))), "");
  const std::string p = probabilities_text(table, 0);
  struct Case { const char* name; int index; std::string line; int error_line; const char* message; };
  const Case cases[] = {
      {"duplicate bin", 40, "4 4 4 " + p, 41, "bin (0,0,0) already given at line 1"},
      {"out of range", 7, "256 4 4 " + p, 8, "column 1: 256 is not an 8-bit value"},
      {"negative", 7, "4 -4 4 " + p, 8, "column 2: -4 is not an 8-bit value"},
      {"13 columns", 3, "4 4 " + p, 4, "expected 14 whitespace-separated numbers"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> changed = lines;
    changed[c.index] = c.line;
    const fs::path file = write("bad.txt", join_lines(changed));
    const std::string error = load_error(file);
    EXPECT_THAT(error, HasSubstr(file.string() + ':' + std::to_string(c.error_line) + ':')) << c.name;
    EXPECT_THAT(error, HasSubstr(c.message)) << c.name;
  }
  // Bin indices must be whole numbers.
  std::vector<std::string> indices;
  for (int row = 0; row < kColorTableRows; ++row) {
    indices.push_back(std::to_string(row % 32) + ' ' + std::to_string(row / 32 % 32) + ' ' +
                      std::to_string(row / 1024) + ' ' + probabilities_text(table, row));
  }
  indices[5] = "5.5 0 0 " + probabilities_text(table, 5);
  const fs::path file = write("fractional_index.txt", join_lines(indices));
  EXPECT_THAT(load_error(file), HasSubstr(file.string() + ":6: column 1: 5.5 is not a bin index 0..31"));
}

TEST(ColorNamesDerived, EmbeddedTableIsTheShippedFile) {
  const ColorNamesTable& derived = ColorNamesTable::derived();
  EXPECT_EQ(derived.source(), "derived:" + std::string(kDerivedColorNamesVersion));
  const ColorNamesTable shipped = ColorNamesTable::load(shipped_derived_csv());
  expect_same_rows(derived, shipped, 0.0);
}

TEST(ColorNamesDerived, ParsedOnceAcrossThreads) {
  std::vector<const ColorNamesTable*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    threads.emplace_back([&seen, k] { seen[k] = &ColorNamesTable::derived(); });
  }
  for (std::thread& t : threads) t.join();
  for (const ColorNamesTable* table : seen) EXPECT_EQ(table, seen.front());
}

TEST(ColorNamesDerived, PureColoursGetTheirNames) {
  const ColorNamesTable& table = ColorNamesTable::derived();
  struct Case { int r, g, b; const char* name; };
  const Case cases[] = {{255, 0, 0, "red"},       {0, 255, 0, "green"},       {0, 0, 255, "blue"},
                        {255, 255, 0, "yellow"},  {255, 255, 255, "white"},   {0, 0, 0, "black"},
                        {128, 128, 128, "grey"},  {255, 128, 0, "orange"},    {128, 0, 128, "purple"},
                        {120, 80, 40, "brown"},   {255, 192, 203, "pink"}};
  for (const Case& c : cases) {
    const int top = table.top_name(static_cast<std::uint8_t>(c.r), static_cast<std::uint8_t>(c.g),
                                   static_cast<std::uint8_t>(c.b));
    EXPECT_EQ(color_name_labels()[top], c.name) << rgb_name(c.r, c.g, c.b);
  }
}

TEST(ColorNamesDerivation, NamesAndTerms) {
  EXPECT_EQ(normalized_colour_name("Dark Slate Grey"), "darkslategray");
  EXPECT_EQ(base_colour_name("antiquewhite4"), "antiquewhite");
  EXPECT_EQ(base_colour_name("gray100"), "gray");
  EXPECT_EQ(basic_term_of("red"), color_name_index("red"));
  EXPECT_EQ(basic_term_of("darkslategray"), color_name_index("grey"));
  EXPECT_EQ(basic_term_of("navyblue"), color_name_index("blue"));  // synonym and term agree
  EXPECT_EQ(basic_term_of("darkgoldenrod"), color_name_index("yellow"));
  EXPECT_EQ(basic_term_of("darkmagenta"), color_name_index("purple"));
  EXPECT_EQ(basic_term_of("orangered"), -2);
  EXPECT_EQ(basic_term_of("mediumvioletred"), -2);  // violet (purple) + red
  EXPECT_EQ(basic_term_of("cyan"), -1);
  EXPECT_EQ(basic_term_of("salmon"), -1);
}

TEST(ColorNamesDerivation, CieLabOfKnownColours) {
  double lab[3];
  srgb_to_lab(255, 255, 255, lab);
  EXPECT_NEAR(lab[0], 100, 0.01);
  EXPECT_NEAR(lab[1], 0, 0.01);
  EXPECT_NEAR(lab[2], 0, 0.01);
  // The usual sRGB red: L 53.24, a 80.09, b 67.20; the 4-digit matrix moves it by a few hundredths.
  srgb_to_lab(255, 0, 0, lab);
  EXPECT_NEAR(lab[0], 53.24, 0.05);
  EXPECT_NEAR(lab[1], 80.09, 0.05);
  EXPECT_NEAR(lab[2], 67.20, 0.05);
  srgb_to_lab(0, 0, 0, lab);
  EXPECT_NEAR(lab[0], 0, 1e-9);
}

TEST_F(ColorNamesFiles, X11ColoursAreReadAndBadLinesNamed) {
  const fs::path good = write("rgb.txt", "! comment\n255 0 0\t\tred\n 0 0 128 navy blue\n");
  const std::vector<X11Colour> colours = read_x11_colours(good);
  ASSERT_EQ(colours.size(), 2u);
  EXPECT_EQ(colours[1].name, "navy blue");
  EXPECT_EQ(colours[1].b, 128);
  EXPECT_EQ(colours[1].line, 3);
  const fs::path bad = write("bad_rgb.txt", "255 0 0 red\n1 2 x blue\n");
  EXPECT_THROW(
      {
        try {
          read_x11_colours(bad);
        } catch (const visionpipe::Error& e) {
          EXPECT_THAT(e.what(), HasSubstr(bad.string() + ":2:"));
          throw;
        }
      },
      visionpipe::Error);
  const fs::path range = write("range_rgb.txt", "255 0 300 red\n");
  EXPECT_THROW(read_x11_colours(range), visionpipe::Error);
  EXPECT_THROW(read_x11_colours(dir_ / "absent.txt"), visionpipe::Error);
}

TEST(ColorNamesDerivation, SamplesFollowTheVariantRules) {
  if (!fs::is_regular_file(kX11Colours)) GTEST_SKIP() << kX11Colours << " absent (Debian package x11-common)";
  const std::vector<LabelledSample> samples = label_x11_colours(read_x11_colours(kX11Colours));
  const auto has = [&samples](std::string_view name) {
    return std::any_of(samples.begin(), samples.end(), [name](const LabelledSample& s) { return s.name == name; });
  };
  EXPECT_TRUE(has("red"));
  EXPECT_TRUE(has("red4"));           // hue name: shades kept
  EXPECT_TRUE(has("darkslategray"));  // lightness name, no variant number
  EXPECT_FALSE(has("gray50"));        // the grey ramp
  EXPECT_FALSE(has("antiquewhite4"));
  EXPECT_FALSE(has("chocolate1"));
  EXPECT_FALSE(has("orangered"));     // two terms
  EXPECT_FALSE(has("turquoise"));     // no term
  std::vector<int> per_name(kColorNameCount, 0);
  for (const LabelledSample& s : samples) ++per_name[s.label];
  for (int c = 0; c < kColorNameCount; ++c) EXPECT_GT(per_name[c], 0) << color_name_labels()[c];
}

// Reproducibility: regenerating from Debian's rgb.txt gives the shipped file byte for byte.
TEST(ColorNamesDerivation, RegeneratesTheShippedTableByteForByte) {
  if (!fs::is_regular_file(kX11Colours)) GTEST_SKIP() << kX11Colours << " absent (Debian package x11-common)";
  const Derivation derivation = derive_color_names(kX11Colours);
  EXPECT_EQ(derivation.sigma, 8.0);  // selected by leave-one-out over the X11 samples (README)
  const std::string shipped = read_text(shipped_derived_csv());
  ASSERT_EQ(derivation.csv.size(), shipped.size());
  EXPECT_TRUE(derivation.csv == shipped) << "share/colornames/derived_w2c.csv is not the output of the derivation; "
                                            "rerun visionpipe_derive_color_names";
  // The output is itself a valid table.
  const ColorNamesTable parsed = ColorNamesTable::parse(derivation.csv, "regenerated");
  EXPECT_EQ(parsed.top_name(255, 0, 0), color_name_index("red"));
}

// Agreement of the derived table's top name with the published table's, over the 32768 bins.
TEST(ColorNamesDerived, TopNameAgreesWithThePublishedTable) {
  const fs::path file = published_csv();
  if (file.empty()) GTEST_SKIP() << "shared data (colornames/w2c.csv) not present";
  const ColorNamesTable published = ColorNamesTable::load(file);
  const ColorNamesTable& derived = ColorNamesTable::derived();
  int agree = 0;
  double weighted_agree = 0, weight = 0;
  for (int row = 0; row < kColorTableRows; ++row) {
    const int top = published.top_name_of_row(row);
    const double confidence = published.row(row)[top];
    weight += confidence;
    if (derived.top_name_of_row(row) == top) {
      ++agree;
      weighted_agree += confidence;
    }
  }
  const double agreement_pct = 100.0 * agree / kColorTableRows;
  const double weighted_pct = 100.0 * weighted_agree / weight;
  RecordProperty("agreement_pct", std::to_string(agreement_pct));
  std::printf("top name agrees on %.2f %% of the bins, %.2f %% weighted by the published top probability\n",
              agreement_pct, weighted_pct);
  // Measured 79.23 % and 83.97 % (share/colornames/README.md). Both tables are fixed, so the figure
  // only moves when the method or the shipped file changes; the bounds allow about one point of
  // drift from a method change and fail on anything larger.
  EXPECT_GE(agreement_pct, 78.0);
  EXPECT_GE(weighted_pct, 83.0);
}

}  // namespace
