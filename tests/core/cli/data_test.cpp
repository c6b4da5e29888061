// `visionpipe data list|verify` and `--var`, run as a user runs them: a catalogue written by the
// test with checksums from coreutils' sha256sum (so our SHA-256 is checked against another one),
// a changed, a missing and an extra file, the shipped catalogue against the shared data, and every
// ${data}/... path of a shipped pipeline inside a catalogued set.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using visionpipe::cli_test::ProcessResult;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

std::string show(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + "\n--- stdout ---\n" + r.out + "\n--- stderr ---\n" + r.err;
}

fs::path shared_data() {
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) return env;
  return fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
}

class DataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "cli-scratch" /
               (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  // visionpipe with the environment it would have on a user's machine without VISIONPIPE_DATA.
  static ProcessResult vp(const std::vector<std::string>& args, const std::vector<std::string>& env = {}) {
    std::vector<std::string> all = {"-u", "VISIONPIPE_DATA"};
    all.insert(all.end(), env.begin(), env.end());
    all.push_back(VISIONPIPE_CLI);
    all.insert(all.end(), args.begin(), args.end());
    return visionpipe::cli_test::run_process("/usr/bin/env", all, std::chrono::seconds(120));
  }

  // A data folder with one set, `tiny` (two files in two folders), and a catalogue whose checksum
  // list sha256sum wrote.
  void make_tiny_set() {
    write_text(data() / "tiny-set" / "left" / "a.txt", "left view\n");
    write_text(data() / "tiny-set" / "right" / "b.txt", std::string(100000, 'x'));
    fs::create_directories(scratch_ / "catalogue");
    const ProcessResult sums = visionpipe::cli_test::run_process(
        "/bin/sh", {"-c", "cd '" + (data() / "tiny-set").string() + "' && sha256sum left/a.txt right/b.txt > '" +
                              (scratch_ / "catalogue" / "tiny.sha256").string() + "'"});
    ASSERT_EQ(sums.exit_code, 0) << show(sums);
    write_text(catalogue(), R"(datasets:
  - name: tiny
    title: a test set
    folder: tiny-set
    source: written by the test
    layout:
      description: left/ and right/, one text each
      required: ["left/*.txt", right/b.txt]
    checksums: tiny.sha256
  - name: absent
    title: a set this folder does not hold
    folder: elsewhere
    source: nowhere
    layout: {description: anything, required: [x]}
    checksums: null
)");
  }
  fs::path data() const { return scratch_ / "data"; }
  fs::path catalogue() const { return scratch_ / "catalogue" / "datasets.yaml"; }
  fs::path scratch_;
};

TEST_F(DataTest, AnIntactSetVerifiesAndAbsentSetsAreNotChecked) {
  make_tiny_set();
  const auto r = vp({"data", "verify", data().string(), "--catalogue", catalogue().string(), "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  const json out = json::parse(r.out);
  ASSERT_EQ(out.at("datasets").size(), 1u);  // `absent` is not in the folder and was not named
  const json& tiny = out.at("datasets")[0];
  EXPECT_EQ(tiny.at("name"), "tiny");
  EXPECT_EQ(tiny.at("files"), 2);
  EXPECT_EQ(tiny.at("layout_checked"), 2);
  EXPECT_EQ(tiny.at("checksums_matched"), 2);
  EXPECT_EQ(tiny.at("extra_files"), 0);

  const auto text = vp({"data", "verify", data().string(), "--catalogue", catalogue().string()});
  EXPECT_EQ(text.exit_code, 0) << show(text);
  EXPECT_THAT(text.out, HasSubstr("tiny: ok, 2 files, layout 2 checked, 2 checksums match"));
}

TEST_F(DataTest, AChangedAMissingAndAnExtraFileAreEachNamed) {
  make_tiny_set();
  write_text(data() / "tiny-set" / "left" / "a.txt", "left viex\n");  // one byte changed
  fs::remove(data() / "tiny-set" / "right" / "b.txt");
  write_text(data() / "tiny-set" / "notes.md", "mine\n");
  const auto r = vp({"data", "verify", data().string(), "--catalogue", catalogue().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.out, HasSubstr((data() / "tiny-set" / "left" / "a.txt").string() + ": SHA-256 "));
  EXPECT_THAT(r.out, HasSubstr("(tiny.sha256:1)"));
  EXPECT_THAT(r.out, HasSubstr((data() / "tiny-set" / "right" / "b.txt").string() + ": missing (the layout requires it)"));
  EXPECT_THAT(r.out, HasSubstr((data() / "tiny-set" / "right" / "b.txt").string() + ": missing (tiny.sha256:2)"));
  EXPECT_THAT(r.out, HasSubstr("tiny: FAILED, 2 files, layout 2 checked, 0 checksums match, 1 files not in the list"));
}

TEST_F(DataTest, NamedSetsMustBeThereAndUnknownNamesAreUsageErrors) {
  make_tiny_set();
  const auto absent = vp({"data", "verify", data().string(), "--catalogue", catalogue().string(), "--dataset", "absent"});
  EXPECT_EQ(absent.exit_code, 1) << show(absent);
  EXPECT_THAT(absent.out, HasSubstr((data() / "elsewhere").string() + ": not found"));

  const auto unknown = vp({"data", "verify", data().string(), "--catalogue", catalogue().string(), "--dataset", "tinny"});
  EXPECT_EQ(unknown.exit_code, 2) << show(unknown);
  EXPECT_THAT(unknown.err, HasSubstr("no data set 'tinny'"));
  EXPECT_THAT(unknown.err, HasSubstr("tiny"));  // the suggestion

  const auto nothing = vp({"data", "verify", (scratch_ / "empty").string(), "--catalogue", catalogue().string()});
  EXPECT_EQ(nothing.exit_code, 1) << show(nothing);
  EXPECT_THAT(nothing.out, HasSubstr("no data set of"));
}

TEST_F(DataTest, ABadCatalogueIsNamedWithLineAndKey) {
  write_text(catalogue(), "datasets:\n  - name: x\n    title: t\n    folder: ../up\n    source: s\n");
  const auto r = vp({"data", "list", "--catalogue", catalogue().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr(catalogue().string() + ":4:13: key 'folder': must be a relative folder"));

  write_text(catalogue(), "datasets:\n  - name: x\n    title: t\n    folder: f\n    source: s\n    layout: {description: d, required: [a]}\n    checksums: missing.sha256\n");
  const auto missing = vp({"data", "list", "--catalogue", catalogue().string()});
  EXPECT_EQ(missing.exit_code, 1) << show(missing);
  EXPECT_THAT(missing.err, HasSubstr(":7:16: key 'checksums':"));
}

// Without DIR, the folder is ${data} as the pipelines see it: --var data, then VISIONPIPE_DATA.
TEST_F(DataTest, TheDefaultFolderIsTheDataVariable) {
  make_tiny_set();
  const auto by_var = vp({"--var", "data=" + data().string(), "data", "list", "--catalogue", catalogue().string()});
  ASSERT_EQ(by_var.exit_code, 0) << show(by_var);
  EXPECT_THAT(by_var.out, HasSubstr("data folder: " + data().string() + " (--var data)"));
  EXPECT_THAT(by_var.out, HasSubstr("tiny  [present]"));
  EXPECT_THAT(by_var.out, HasSubstr("absent  [not here]"));
  const auto by_env = vp({"data", "verify", "--catalogue", catalogue().string()}, {"VISIONPIPE_DATA=" + data().string()});
  EXPECT_EQ(by_env.exit_code, 0) << show(by_env);
  EXPECT_THAT(by_env.out, HasSubstr("(VISIONPIPE_DATA)"));
  const auto bad = vp({"--var", "2x=1", "data", "list"});
  EXPECT_EQ(bad.exit_code, 2) << show(bad);
  EXPECT_THAT(bad.err, HasSubstr("--var"));
}

// The shipped catalogue's checksum lists match the shared data the tests use.
TEST_F(DataTest, TheSharedDataVerifiesAgainstTheShippedCatalogue) {
  if (!fs::is_regular_file(shared_data() / "README.md")) GTEST_SKIP() << "no shared data (set VISIONPIPE_DATA)";
  const auto r = vp({"data", "verify", shared_data().string(), "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  std::set<std::string> verified;
  const json out = json::parse(r.out);
  for (const json& set : out.at("datasets")) {
    verified.insert(set.at("name").get<std::string>());
    EXPECT_TRUE(set.at("ok").get<bool>()) << set.dump(2);
    EXPECT_GT(set.at("checksums_matched").get<int>(), 0) << set.at("name");
  }
  EXPECT_EQ(verified, (std::set<std::string>{"middlebury2001", "middlebury2003", "euroc-v1_01-micro",
                                             "robocup_msl_ball", "colornames"}));
}

// A pipeline that reads data the catalogue does not name would leave its users guessing.
TEST_F(DataTest, EveryDataPathOfAShippedPipelineIsInACataloguedSet) {
  const auto r = vp({"data", "list", "--format", "json"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  std::vector<std::string> folders;
  const json catalogue = json::parse(r.out);
  for (const json& set : catalogue.at("datasets")) folders.push_back(set.at("folder").get<std::string>());
  const std::regex data_path(R"(\$\{data\}/([^\s"',:\]\}]+))");
  int paths = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines")) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string text = read_text(entry.path());
    for (std::sregex_iterator it(text.begin(), text.end(), data_path), end; it != end; ++it) {
      const std::string path = (*it)[1];
      ++paths;
      EXPECT_TRUE(std::any_of(folders.begin(), folders.end(),
                              [&path](const std::string& f) { return path == f || path.rfind(f + "/", 0) == 0; }))
          << entry.path() << ": ${data}/" << path << " is in no set of share/datasets.yaml";
    }
  }
  EXPECT_GE(paths, 20);  // the Middlebury, EuRoC and RoboCup pipelines
}

}  // namespace
