// The visionpipe binary, run as a user runs it: exit status, stdout, stderr and files written.
#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "process.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/version.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using visionpipe::cli_test::ProcessResult;

const fs::path kData = fs::path(VISIONPIPE_SOURCE_DIR) / "tests" / "core" / "cli" / "data";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

json read_json(const fs::path& file) {
  EXPECT_TRUE(fs::is_regular_file(file)) << file;
  return json::parse(read_text(file));  // throws (failing the test) on a truncated file
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Describes a result for failure messages.
std::string show(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.timed_out ? " (timed out)" : "") +
         (r.killed_by ? " (killed by signal " + std::to_string(r.killed_by) + ")" : "") +
         "\n--- stdout ---\n" + r.out + "\n--- stderr ---\n" + r.err;
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "cli-scratch" /
               (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }

  static ProcessResult vp(const std::vector<std::string>& args) {
    return visionpipe::cli_test::run_process(VISIONPIPE_CLI, args);
  }
  static std::string data(const std::string& name) { return (kData / name).string(); }
  const fs::path& scratch() const { return scratch_; }

  // The stages the binary loads by default, loaded here too, to compare against what it prints.
  static const visionpipe::core::Registry& registry() {
    static visionpipe::core::Registry* r = [] {
      auto* reg = new visionpipe::core::Registry;
      reg->load_directory(VISIONPIPE_PLUGIN_DIR);
      return reg;
    }();
    return *r;
  }

 private:
  fs::path scratch_;
};

// --- exit status 2: the command line itself is wrong --------------------------------------------

TEST_F(CliTest, NoCommandIsAUsageError) {
  const auto r = vp({});
  EXPECT_EQ(r.exit_code, 2) << show(r);
}

TEST_F(CliTest, UnknownCommandIsAUsageError) {
  const auto r = vp({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2) << show(r);
  EXPECT_THAT(r.err, HasSubstr("frobnicate"));
}

TEST_F(CliTest, MissingArgumentsAreUsageErrors) {
  for (const std::string command : {"validate", "run", "graph", "describe"}) {
    const auto r = vp({command});
    EXPECT_EQ(r.exit_code, 2) << command << ": " << show(r);
  }
}

TEST_F(CliTest, BadOptionValuesAreUsageErrors) {
  const std::string p = data("small.yaml");
  const std::vector<std::vector<std::string>> cases = {
      {"run", p, "--frames", "0"},
      {"run", p, "--frames", "many"},
      {"run", p, "--threads", "-1"},
      {"run", p, "--no-such-option"},
      {"validate", p, "--format", "yaml"},
      {"plugins", "--format", "xml"},
      {"graph", p, "-o", (scratch() / "graph.txt").string()},
      {"run", p, "extra-argument"},  // (validate takes several pipelines: they run together)
  };
  for (const auto& args : cases) {
    const auto r = vp(args);
    EXPECT_EQ(r.exit_code, 2) << testing::PrintToString(args) << ": " << show(r);
  }
  EXPECT_FALSE(fs::exists(scratch() / "graph.txt"));
}

TEST_F(CliTest, BadCountsAreNamedBriefly) {
  // CLI11's own check printed the range up to the largest double, 300 digits.
  for (const std::string option : {"--frames", "--threads"}) {
    const auto r = vp({"run", data("small.yaml"), option, option == "--frames" ? "0" : "-1"});
    EXPECT_EQ(r.exit_code, 2) << show(r);
    EXPECT_THAT(r.err, HasSubstr(option == "--frames" ? "must be a whole number >= 1" : "must be a whole number >= 0"));
    EXPECT_LT(r.err.size(), 300u) << r.err;
  }
}

TEST_F(CliTest, HelpAndVersionSucceed) {
  const auto help = vp({"--help"});
  EXPECT_EQ(help.exit_code, 0) << show(help);
  for (const char* command : {"validate", "run", "plugins", "describe", "graph", "schema"})
    EXPECT_THAT(help.out, HasSubstr(command));
  const auto run_help = vp({"run", "--help"});
  EXPECT_EQ(run_help.exit_code, 0) << show(run_help);
  EXPECT_THAT(run_help.out, HasSubstr("--max-in-flight"));
  const auto version = vp({"--version"});
  EXPECT_EQ(version.exit_code, 0) << show(version);
  EXPECT_THAT(version.out, HasSubstr(visionpipe::kVersion));
}

// --- validate -----------------------------------------------------------------------------------

TEST_F(CliTest, ValidateAcceptsAValidPipeline) {
  const auto r = vp({"validate", data("small.yaml")});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr("small.yaml: ok, 4 nodes"));
}

TEST_F(CliTest, ValidateFollowsExtends) {
  const auto r = vp({"validate", data("endless.yaml")});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr("ok, 4 nodes"));
}

TEST_F(CliTest, ValidateListsEveryErrorWithItsPlace) {
  const auto r = vp({"validate", data("broken.yaml")});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  const std::string file = data("broken.yaml");
  EXPECT_THAT(r.out, HasSubstr(file + ":6:"));
  EXPECT_THAT(r.out, HasSubstr("[unknown_key]"));
  EXPECT_THAT(r.out, HasSubstr("color"));  // the suggestion for "colour"
  EXPECT_THAT(r.out, HasSubstr(file + ":10:"));
  EXPECT_THAT(r.out, HasSubstr("[out_of_range]"));
  EXPECT_THAT(r.out, HasSubstr(file + ":14:"));
  EXPECT_THAT(r.out, HasSubstr("[dangling_reference]"));
  EXPECT_THAT(r.out, HasSubstr(file + ":16:"));
  EXPECT_THAT(r.out, HasSubstr("[unknown_stage]"));
  EXPECT_THAT(r.out, HasSubstr("image.canny"));  // the suggestion for "image.cany"
  EXPECT_THAT(r.out, testing::ContainsRegex("broken\\.yaml: [0-9]+ errors"));
}

TEST_F(CliTest, ValidateJsonNamesKindLineAndColumn) {
  const auto r = vp({"validate", data("broken.yaml"), "--format", "json"});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  const json out = json::parse(r.out);
  EXPECT_EQ(out.at("ok"), false);
  const json& diagnostics = out.at("diagnostics");
  ASSERT_TRUE(diagnostics.is_array());
  EXPECT_GE(out.at("errors").get<int>(), 4);

  struct Expected {
    std::string kind;
    int line;
    std::string node;
  };
  for (const Expected& e : std::vector<Expected>{{"unknown_key", 6, "camera"},
                                                 {"out_of_range", 10, "edges"},
                                                 {"dangling_reference", 14, "stats"},
                                                 {"unknown_stage", 16, "extra"}}) {
    const auto found = std::find_if(diagnostics.begin(), diagnostics.end(), [&](const json& d) {
      return d.at("kind") == e.kind && d.at("line") == e.line && d.at("node") == e.node;
    });
    ASSERT_NE(found, diagnostics.end()) << e.kind << " at line " << e.line << " in " << diagnostics.dump(2);
    EXPECT_GT(found->at("column").get<int>(), 0);
    EXPECT_EQ(found->at("severity"), "error");
    EXPECT_EQ(found->at("file"), data("broken.yaml"));
    EXPECT_FALSE(found->at("message").get<std::string>().empty());
  }
}

TEST_F(CliTest, ValidateAppliesSetOverrides) {
  const auto bad = vp({"validate", data("small.yaml"), "--set", "edges.aperture_size=4"});
  EXPECT_EQ(bad.exit_code, 1) << show(bad);
  EXPECT_THAT(bad.out, HasSubstr("aperture_size"));
  EXPECT_THAT(bad.out, HasSubstr("<command line>"));
  // --set before the file: the file must stay the positional argument.
  const auto good = vp({"validate", "--set", "edges.aperture_size=5", data("small.yaml")});
  EXPECT_EQ(good.exit_code, 0) << show(good);
  const auto malformed = vp({"validate", data("small.yaml"), "--set", "aperture_size=5"});
  EXPECT_EQ(malformed.exit_code, 1) << show(malformed);
  EXPECT_THAT(malformed.out, HasSubstr("[bad_override]"));
}

// The stages and parameters renamed for issue 12 keep their old names for one release: a pipeline
// written with them still validates and runs, and says, at each old name, what to write instead.
TEST_F(CliTest, OldStageAndParameterNamesValidateAndRunWithWarnings) {
  const fs::path pipeline = scratch() / "old-names.yaml";
  std::ofstream(pipeline) << "nodes:\n"
                             "  - id: samples\n"
                             "    stage: sim.detection_samples\n"
                             "    params: {kind: crops, count: 12, seed: 1, size: 32, samples: 1}\n"
                             "  - id: train\n"
                             "    stage: train.hogcn_svm\n"
                             "    params: {model: m.json, features: hog, window_px: 32, cell_px: 8,\n"
                             "             random_negatives_per_frame: 0}\n"
                             "    inputs: {image: samples.image, truth: samples.truth}\n"
                             "  - id: detect\n"
                             "    stage: detect.hogcn_svm\n"
                             "    params: {model: m.json, features: hog, window_px: 32, cell_px: 8, threshold: 0.5}\n"
                             "    inputs: {image: samples.image}\n";
  const std::string file = pipeline.string();
  const auto r = vp({"validate", file});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr(file + ":6:12: warning: node 'train', key 'stage': stage 'train.hogcn_svm' is "
                                      "deprecated: use 'hogcn.train_svm' (the old name goes in the next release) "
                                      "[deprecated]"));
  EXPECT_THAT(r.out, HasSubstr(file + ":11:12: warning: node 'detect', key 'stage': stage 'detect.hogcn_svm' is "
                                      "deprecated: use 'hogcn.detect_svm'"));
  EXPECT_THAT(r.out, HasSubstr(file + ":12:71: warning: node 'detect', key 'threshold': parameter 'threshold' is "
                                      "deprecated: use 'score_threshold'"));
  EXPECT_THAT(r.out, HasSubstr("ok, 3 nodes, 3 warnings"));

  const auto set = vp({"validate", file, "--set", "detect.nms_overlap=0.4", "--format", "json"});
  EXPECT_EQ(set.exit_code, 0) << show(set);
  const json out = json::parse(set.out);
  EXPECT_EQ(out.at("warnings"), 4);
  const json& diagnostics = out.at("diagnostics");
  EXPECT_TRUE(std::any_of(diagnostics.begin(), diagnostics.end(), [](const json& d) {
    return d.at("kind") == "deprecated" && d.at("file") == "<command line>" && d.at("key") == "nms_overlap" &&
           d.at("severity") == "warning";
  })) << diagnostics.dump(2);

  const auto both = vp({"validate", file, "--set", "detect.score_threshold=0.1"});
  EXPECT_EQ(both.exit_code, 1) << show(both);
  EXPECT_THAT(both.out, HasSubstr("parameter 'score_threshold' is given twice"));

  // Only the trainer runs (the detector would read the model before it exists).
  std::ofstream(scratch() / "train-only.yaml") << "extends: old-names.yaml\nremove: [detect]\n";
  const auto run = vp({"run", (scratch() / "train-only.yaml").string(), "--output", (scratch() / "out").string()});
  EXPECT_EQ(run.exit_code, 0) << show(run);
  EXPECT_THAT(run.err, HasSubstr("stage 'train.hogcn_svm' is deprecated"));
  EXPECT_TRUE(fs::is_regular_file(scratch() / "out" / "m.json"));
}

TEST_F(CliTest, DescribeAnOldNameDescribesTheNewStageAndSaysSo) {
  const auto r = vp({"describe", "train.hogcn_svm"});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.err, HasSubstr("stage 'train.hogcn_svm' is deprecated: use 'hogcn.train_svm'"));
  EXPECT_THAT(r.out, HasSubstr("hogcn.train_svm (formerly train.hogcn_svm): "));
  const auto params = vp({"describe", "hogcn.detect_svm"});
  EXPECT_THAT(params.out, HasSubstr("score_threshold (formerly threshold)"));
  const json j = json::parse(vp({"describe", "hogcn.detect_svm", "--format", "json"}).out);
  EXPECT_EQ(j.at("deprecated_names"), json::array({"detect.hogcn_svm"}));
  const json plugins = json::parse(vp({"plugins", "--format", "json"}).out);
  bool listed = false;
  for (const json& plugin : plugins.at("plugins"))
    for (const json& stage : plugin.at("stages"))
      if (stage.at("name") == "hogcn.train_svm") {
        EXPECT_EQ(stage.at("deprecated_names"), json::array({"train.hogcn_svm"}));
        listed = true;
      }
  EXPECT_TRUE(listed) << plugins.dump(2);
}

TEST_F(CliTest, ValidateReportsAMissingFile) {
  const auto r = vp({"validate", (scratch() / "no-such.yaml").string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.out, HasSubstr("no-such.yaml"));
}

TEST_F(CliTest, ValidateChecksInputFilesUnlessToldNotTo) {
  const fs::path pipeline = scratch() / "p.yaml";
  std::ofstream(pipeline) << "nodes:\n  - id: camera\n    stage: io.image_sequence\n    params: {pattern: nowhere/*.png}\n";
  const auto r = vp({"validate", pipeline.string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.out, HasSubstr("p.yaml:4:23: error: node 'camera', key 'pattern': no file matches '" +
                               (scratch() / "nowhere/*.png").string() + "' [missing_file]"));
  const auto unchecked = vp({"validate", pipeline.string(), "--no-file-checks"});
  EXPECT_EQ(unchecked.exit_code, 0) << show(unchecked);
  // The run gets past validation and fails where the files are opened.
  const auto run = vp({"run", pipeline.string(), "--no-file-checks", "--output", (scratch() / "out").string()});
  EXPECT_EQ(run.exit_code, 1) << show(run);
  EXPECT_THAT(run.err, HasSubstr("matches no file"));
}

TEST_F(CliTest, ValidateListsTheFirstHundredErrorsAndCountsTheRest) {
  const fs::path pipeline = scratch() / "many.yaml";
  {
    std::ofstream out(pipeline);
    out << "nodes:\n";
    for (int i = 0; i < 150; ++i) out << "  - {id: n" << i << ", stage: no.such}\n";
  }
  const auto text = vp({"validate", pipeline.string()});
  EXPECT_EQ(text.exit_code, 1);
  EXPECT_EQ(lines_of(text.out).size(), 102u) << text.out;  // 100, the count, the summary
  EXPECT_THAT(text.out, HasSubstr("... and 50 more errors"));
  const auto json_run = vp({"validate", pipeline.string(), "--format", "json"});
  const json j = json::parse(json_run.out);
  EXPECT_EQ(j.at("errors"), 150);
  EXPECT_EQ(j.at("diagnostics_total"), 150);
  EXPECT_EQ(j.at("diagnostics").size(), 100u);
}

// --- run ------------------------------------------------------------------------------------------

TEST_F(CliTest, RunWritesReportsAndSinkOutputs) {
  const fs::path out = scratch() / "nested" / "out";
  const auto r = vp({"run", data("small.yaml"), "--output", out.string(), "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << show(r);

  const json metrics = read_json(out / "metrics.json");
  ASSERT_TRUE(metrics.is_object()) << metrics.dump(2);
  EXPECT_EQ(metrics.at("camera").at("frames_count"), 4) << metrics.dump(2);
  const json timing = read_json(out / "timing.json");
  const std::string timing_text = timing.dump();
  for (const char* node : {"camera", "edges", "stats", "table"}) {
    EXPECT_THAT(timing_text, HasSubstr(node));
    EXPECT_THAT(r.out, HasSubstr(node));  // the timing table
  }
  EXPECT_THAT(r.out, HasSubstr("4 frames"));
  // The sink's relative path resolved against --output.
  const auto rows = lines_of(read_text(out / "per_frame.csv"));
  EXPECT_EQ(rows.size(), 5u);  // header + one row per frame
  // Stderr is not a terminal here: no progress line.
  EXPECT_THAT(r.err, testing::Not(HasSubstr("fps")));
}

TEST_F(CliTest, RunStopsAfterFrames) {
  const fs::path out = scratch() / "out";
  const auto r = vp({"run", data("endless.yaml"), "--frames", "3", "--output", out.string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_EQ(read_json(out / "metrics.json").at("camera").at("frames_count"), 3);
  EXPECT_EQ(lines_of(read_text(out / "per_frame.csv")).size(), 4u);
}

// --live and --realtime pace timed sources; a frame-by-frame pipeline is refused before anything runs.
TEST_F(CliTest, RunLiveOrRealtimeNeedsTimedSources) {
  for (const char* flag : {"--live", "--realtime"}) {
    const fs::path out = scratch() / "never";
    const auto r = vp({"run", data("small.yaml"), flag, "--output", out.string()});
    EXPECT_EQ(r.exit_code, 1) << show(r);
    EXPECT_THAT(r.err, HasSubstr(std::string(flag) + " paces timed sources, and no source of"));
    EXPECT_FALSE(fs::exists(out));
  }
  const auto zero = vp({"run", data("small.yaml"), "--live", "--live-buffer", "0"});
  EXPECT_NE(zero.exit_code, 0) << show(zero);
  EXPECT_THAT(zero.err, HasSubstr("--live-buffer"));
}

TEST_F(CliTest, RunWritesATrace) {
  const fs::path trace = scratch() / "trace.json";
  const auto r = vp({"run", data("small.yaml"), "--output", (scratch() / "out").string(), "--trace",
                     trace.string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  const json events = read_json(trace);
  const json& list = events.is_array() ? events : events.at("traceEvents");
  EXPECT_FALSE(list.empty());
  EXPECT_THAT(list.dump(), HasSubstr("edges"));
}

TEST_F(CliTest, RunRefusesAnInvalidPipelineBeforeCreatingAnything) {
  const fs::path out = scratch() / "never";
  const auto r = vp({"run", data("broken.yaml"), "--output", out.string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("[unknown_stage]"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, RunFailureNamesNodeAndFrameAndStillReports) {
  const fs::path out = scratch() / "out";
  const auto r = vp({"run", data("failing.yaml"), "--output", out.string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("camera"));
  EXPECT_THAT(r.err, HasSubstr("frame 2"));
  EXPECT_THAT(r.err, HasSubstr("not_an_image.pgm"));
  // What ran before the failure is on record, in complete files.
  EXPECT_TRUE(read_json(out / "metrics.json").is_object());
  EXPECT_TRUE(read_json(out / "timing.json").is_object() || read_json(out / "timing.json").is_array());
}

TEST_F(CliTest, SigintStopsARunningPipelineWithCompleteFiles) {
  const fs::path out = scratch() / "out";
  bool signalled = false;
  const auto r = visionpipe::cli_test::run_with_terminal_stderr(
      VISIONPIPE_CLI, {"run", data("endless.yaml"), "--output", out.string()},
      [&](pid_t pid, const std::string& err) {
        // The progress line shows frames are flowing: now interrupt, as Ctrl-C would.
        if (!signalled && err.find("fps") != std::string::npos) {
          signalled = true;
          ::kill(pid, SIGINT);
        }
      });
  ASSERT_TRUE(signalled) << show(r);
  ASSERT_FALSE(r.timed_out) << show(r);
  EXPECT_NE(r.exit_code, 0) << show(r);
  EXPECT_EQ(r.killed_by, 0) << "the signal was not handled: " << show(r);
  EXPECT_EQ(r.exit_code, 130) << show(r);  // exited with 128 + SIGINT, as shells report Ctrl-C
  EXPECT_THAT(r.err, HasSubstr("frames "));
  EXPECT_THAT(r.err, HasSubstr("interrupted"));

  const json metrics = read_json(out / "metrics.json");
  const auto frames = metrics.at("camera").at("frames_count").get<long>();
  EXPECT_GT(frames, 0);
  read_json(out / "timing.json");
  // The sink's file is whole: a header and one complete row per frame it saw.
  const std::string csv = read_text(out / "per_frame.csv");
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  const auto rows = lines_of(csv);
  ASSERT_GE(rows.size(), 2u);
  const auto fields = std::count(rows[0].begin(), rows[0].end(), ',');
  for (const auto& row : rows) EXPECT_EQ(std::count(row.begin(), row.end(), ','), fields) << row;
  EXPECT_LE(static_cast<long>(rows.size()) - 1, frames);
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

// --- plugins ------------------------------------------------------------------------------------

TEST_F(CliTest, PluginsListsFilesVersionsAndStages) {
  const auto r = vp({"plugins"});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  for (const auto& p : registry().plugins()) {
    EXPECT_THAT(r.out, HasSubstr(p.file.string()));
    EXPECT_THAT(r.out, HasSubstr(p.name + " " + p.version + " (API " + std::to_string(p.api_version) + ")"));
    for (const auto& s : p.stages) EXPECT_THAT(r.out, HasSubstr(s));
  }

  const auto j = vp({"plugins", "--format", "json"});
  EXPECT_EQ(j.exit_code, 0) << show(j);
  const json out = json::parse(j.out);
  EXPECT_TRUE(out.at("errors").empty());
  const auto io = std::find_if(out.at("plugins").begin(), out.at("plugins").end(),
                               [](const json& p) { return p.at("name") == "io"; });
  ASSERT_NE(io, out.at("plugins").end()) << j.out;
  EXPECT_EQ(io->at("api_version"), visionpipe::kApiVersion);
  EXPECT_THAT(io->at("stages").dump(), HasSubstr("io.image_sequence"));
}

TEST_F(CliTest, PluginsReportsLoadErrorsAndFails) {
  const fs::path dir = scratch() / "plugins";
  fs::create_directories(dir);
  std::ofstream(dir / "visionpipe-fake.so") << "a text file, not a shared library\n";

  const auto r = vp({"--plugin-path", dir.string(), "plugins"});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.out, HasSubstr("load errors"));
  EXPECT_THAT(r.out, HasSubstr((dir / "visionpipe-fake.so").string()));

  const auto j = vp({"plugins", "--plugin-path", dir.string(), "--format", "json"});
  EXPECT_EQ(j.exit_code, 1) << show(j);
  const json errors = json::parse(j.out).at("errors");
  ASSERT_EQ(errors.size(), 1u) << j.out;
  EXPECT_EQ(errors[0].at("file"), (dir / "visionpipe-fake.so").string());

  const auto missing = vp({"plugins", "--plugin-path", (scratch() / "absent").string()});
  EXPECT_EQ(missing.exit_code, 1) << show(missing);
  EXPECT_THAT(missing.out, HasSubstr("absent"));
}

// A plugin that segfaults while registering (tried in a child process first) is a load error with
// its path and the signal; the command itself survives and lists the other plugins.
TEST_F(CliTest, PluginThatCrashesWhileRegisteringIsReportedAndTheOthersLoad) {
  const std::string crashing =
      (fs::canonical(VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR) / "visionpipe-test_crash_on_register.so").string();
  const auto r = vp({"--plugin-path", VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR, "plugins", "--format", "json"});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_EQ(r.killed_by, 0) << show(r);
  const json out = json::parse(r.out);
  ASSERT_EQ(out.at("errors").size(), 1u) << r.out;
  EXPECT_EQ(out.at("errors")[0].at("file"), crashing);
  EXPECT_THAT(out.at("errors")[0].at("message").get<std::string>(), HasSubstr("SIGSEGV"));
  EXPECT_THAT(out.at("plugins").dump(), HasSubstr("io.image_sequence"));
}

// --- describe -----------------------------------------------------------------------------------

// Every stage's section of `describe --all` (one process: each loads every plugin, about 1 s on
// two cores; `describe STAGE` prints the same section, checked for some stages below).
TEST_F(CliTest, DescribeShowsEveryPortAndParameterOfEveryStage) {
  ASSERT_FALSE(registry().stage_names().empty());
  const auto all = vp({"describe", "--all"});
  ASSERT_EQ(all.exit_code, 0) << show(all);
  std::map<size_t, std::string> section_starts;  // offset of "name: summary" -> name
  for (const auto& name : registry().stage_names()) {
    const auto& info = registry().find_stage(name)->info;
    const size_t at = all.out.find("\n" + name + ": " + info.summary + "\n");
    ASSERT_NE(at, std::string::npos) << name << " has no section in describe --all";
    section_starts.emplace(at + 1, name);
  }
  for (auto it = section_starts.begin(); it != section_starts.end(); ++it) {
    const std::string& name = it->second;
    const auto& info = registry().find_stage(name)->info;
    const auto next = std::next(it);
    const std::string section =
        all.out.substr(it->first, next == section_starts.end() ? std::string::npos : next->first - it->first);
    EXPECT_THAT(section, HasSubstr(info.summary));
    for (const auto& p : info.contract.inputs) EXPECT_THAT(section, HasSubstr(p.name)) << name;
    for (const auto& p : info.contract.outputs) EXPECT_THAT(section, HasSubstr(p.name)) << name;
    for (const auto& p : info.contract.params) {
      EXPECT_THAT(section, HasSubstr(p.name)) << name;
      EXPECT_THAT(section, HasSubstr(p.doc)) << name;
    }
  }
}

// JSON for a source, a filter and a sink (each run loads every plugin: not all stages, for time).
TEST_F(CliTest, DescribeJsonListsThePortsAndParametersInOrder) {
  for (const std::string name : {"io.image_sequence", "image.canny", "io.metrics_writer"}) {
    const auto* entry = registry().find_stage(name);
    ASSERT_NE(entry, nullptr) << name;
    const auto& contract = entry->info.contract;
    const auto j = vp({"describe", name, "--format", "json"});
    ASSERT_EQ(j.exit_code, 0) << name << ": " << show(j);
    const json out = json::parse(j.out);
    EXPECT_EQ(out.at("name"), name);
    ASSERT_EQ(out.at("params").size(), contract.params.size()) << name;
    for (size_t i = 0; i < contract.params.size(); ++i) {
      EXPECT_EQ(out["params"][i].at("name"), contract.params[i].name);
      EXPECT_EQ(out["params"][i].at("type"), visionpipe::to_string(contract.params[i].type));
      EXPECT_EQ(out["params"][i].at("doc"), contract.params[i].doc);
      EXPECT_EQ(out["params"][i].at("required"), contract.params[i].required);
    }
    ASSERT_EQ(out.at("inputs").size(), contract.inputs.size()) << name;
    for (size_t i = 0; i < contract.inputs.size(); ++i) {
      EXPECT_EQ(out["inputs"][i].at("name"), contract.inputs[i].name);
      EXPECT_EQ(out["inputs"][i].at("type"), contract.inputs[i].type);
      EXPECT_EQ(out["inputs"][i].at("required"), contract.inputs[i].required);
    }
    ASSERT_EQ(out.at("outputs").size(), contract.outputs.size()) << name;
    for (size_t i = 0; i < contract.outputs.size(); ++i)
      EXPECT_EQ(out["outputs"][i].at("type"), contract.outputs[i].type);
  }
}

TEST_F(CliTest, DescribeShowsDefaultsRangesUnitsAndChecks) {
  const auto r = vp({"describe", "image.canny"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  // aperture_size: int, default 3, range [3, 7], unit px, check odd.
  EXPECT_THAT(r.out, testing::ContainsRegex("aperture_size +int +3 +\\[3, 7\\] +px +odd"));
  EXPECT_THAT(r.out, HasSubstr("plugin: image"));

  const json j = json::parse(vp({"describe", "io.image_sequence", "--format", "json"}).out);
  const auto color = std::find_if(j.at("params").begin(), j.at("params").end(),
                                  [](const json& p) { return p.at("name") == "color"; });
  ASSERT_NE(color, j.at("params").end());
  EXPECT_EQ(color->at("type"), "enum");
  EXPECT_EQ(color->at("default"), "color");
  EXPECT_THAT(color->at("choices").get<std::vector<std::string>>(), testing::Contains("gray"));
  EXPECT_EQ(j.at("outputs")[0].at("type"), "image");
  EXPECT_THAT(j.at("plugin").at("file").get<std::string>(), HasSubstr("visionpipe-io.so"));
}

TEST_F(CliTest, DescribeUnknownStageSuggestsTheNearest) {
  const auto r = vp({"describe", "image.cany"});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("unknown stage 'image.cany'"));
  EXPECT_THAT(r.err, HasSubstr("did you mean 'image.canny'"));
}

// The stage declaring metrics is in the describe_fixture plugin (describe_fixture_plugin.cpp).
TEST_F(CliTest, DescribeShowsTheDeclaredMetrics) {
  const auto text = vp({"--plugin-path", VISIONPIPE_DESCRIBE_FIXTURE_DIR, "describe", "describe_fixture.probe"});
  ASSERT_EQ(text.exit_code, 0) << show(text);
  EXPECT_THAT(text.out, testing::ContainsRegex("frames_count +count +none +frames seen"));
  EXPECT_THAT(text.out, testing::ContainsRegex("frame\\{frame\\}_error_px +px +lower +error of one frame"));
  EXPECT_THAT(text.out, testing::ContainsRegex("recall_pct +pct +higher +share of frames found"));

  const auto j = vp({"--plugin-path", VISIONPIPE_DESCRIBE_FIXTURE_DIR, "describe", "describe_fixture.probe",
                     "--format", "json"});
  ASSERT_EQ(j.exit_code, 0) << show(j);
  const json metrics = json::parse(j.out).at("metrics");
  ASSERT_EQ(metrics.size(), 3u);
  EXPECT_EQ(metrics[1], json({{"name", "frame{frame}_error_px"}, {"unit", "px"}, {"goal", "lower"},
                              {"doc", "error of one frame"}}));

}

TEST_F(CliTest, DescribeAllMarkdownHasEveryStageSortedAndNoMachinePaths) {
  const fs::path file = scratch() / "reference" / "stages.md";
  const auto r = vp({"describe", "--all", "--format", "markdown", "-o", file.string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_TRUE(r.out.empty()) << r.out;
  const std::string md = read_text(file);
  // Written through a temporary beside it, renamed: nothing else is left in the folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(file.parent_path()), fs::directory_iterator{}), 1);

  for (const auto& p : registry().plugins()) {
    const auto heading = md.find("\n## Plugin " + p.name + "\n");
    ASSERT_NE(heading, std::string::npos) << p.name;
    std::vector<std::string> sorted = p.stages;
    std::sort(sorted.begin(), sorted.end());
    size_t previous = heading;
    for (const auto& name : sorted) {
      const auto& info = registry().find_stage(name)->info;
      const auto at = md.find("\n### " + name + "\n\n" + info.summary + "\n", previous);
      ASSERT_NE(at, std::string::npos) << name << " missing or out of order";
      previous = at;
      for (const auto& param : info.contract.params) {
        std::string cell = param.name;  // a renamed parameter shows its former names beside it
        for (size_t k = 0; k < param.deprecated_aliases.size(); ++k)
          cell += (k ? ", " : " (formerly ") + param.deprecated_aliases[k] + (k + 1 == param.deprecated_aliases.size() ? ")" : "");
        EXPECT_THAT(md, HasSubstr("| `" + cell + "` |")) << name;
      }
      // An array input is printed `name[]` (geometry.transform's transforms).
      for (const auto& port : info.contract.inputs)
        EXPECT_THAT(md, HasSubstr("| `" + port.name + (port.array ? "[]" : "") + "` |")) << name;
    }
  }
  for (const auto& t : registry().packet_types()) EXPECT_THAT(md, HasSubstr("| `" + t.name + "` |"));
  EXPECT_THAT(md, HasSubstr("| `image` | SDK |"));
  EXPECT_THAT(md, testing::Not(HasSubstr(VISIONPIPE_BINARY_DIR)));
  EXPECT_THAT(md, testing::Not(HasSubstr(VISIONPIPE_SOURCE_DIR)));
  EXPECT_THAT(md, testing::Not(HasSubstr("visionpipe-io.so")));

  // Deterministic: the same bytes on stdout as in the file.
  const auto again = vp({"describe", "--all", "--format", "markdown"});
  ASSERT_EQ(again.exit_code, 0) << show(again);
  EXPECT_EQ(again.out, md);
}

TEST_F(CliTest, DescribeAllMarkdownEscapesCellsAndListsMetricsAndPacketTypes) {
  const auto r = vp({"--plugin-path", VISIONPIPE_DESCRIBE_FIXTURE_DIR, "describe", "--all", "--format", "markdown"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr("## Plugin describe_fixture\n\nVersion 0.2.0, plugin API " +
                               std::to_string(visionpipe::kApiVersion) + ". fixture for the describe tests.\n"));
  EXPECT_THAT(r.out, HasSubstr("| `mode` | enum | `a` | a\\|b | - | - | a \\| b: which tally |"));
  EXPECT_THAT(r.out, HasSubstr("| `window` | int | `3` | [1, 9] | frames | - | frames per window |"));
  EXPECT_THAT(r.out, HasSubstr("| `frame{frame}_error_px` | px | lower | error of one frame |"));
  EXPECT_THAT(r.out, HasSubstr("| `describe_fixture.tally` | describe_fixture | a running total, for the describe tests |"));
  EXPECT_THAT(r.out, HasSubstr("[describe_fixture.probe](#describe_fixtureprobe)"));
}

TEST_F(CliTest, DescribeAllJsonAndTextListEveryStage) {
  const auto j = vp({"describe", "--all", "--format", "json"});
  ASSERT_EQ(j.exit_code, 0) << show(j);
  const json out = json::parse(j.out);
  std::vector<std::string> plugin_names, stage_names;
  for (const auto& p : out.at("plugins")) {
    plugin_names.push_back(p.at("name"));
    EXPECT_FALSE(p.contains("file")) << p.at("name");
    for (const auto& stage : p.at("stages")) {
      stage_names.push_back(stage.at("name"));
      const auto& contract = registry().find_stage(stage_names.back())->info.contract;
      EXPECT_EQ(stage.at("params").size(), contract.params.size()) << stage_names.back();
      EXPECT_EQ(stage.at("metrics").size(), contract.metrics.size()) << stage_names.back();
    }
  }
  EXPECT_TRUE(std::is_sorted(plugin_names.begin(), plugin_names.end()));
  std::sort(stage_names.begin(), stage_names.end());
  EXPECT_EQ(stage_names, registry().stage_names());
  EXPECT_EQ(out.at("packet_types").size(), registry().packet_types().size());

  const auto text = vp({"describe", "--all"});
  ASSERT_EQ(text.exit_code, 0) << show(text);
  for (const auto& name : registry().stage_names()) EXPECT_THAT(text.out, HasSubstr("\n" + name + ": ")) << name;
  EXPECT_THAT(text.out, HasSubstr("packet types:"));
}

TEST_F(CliTest, DescribeAllWritesNothingWhenAPluginFailsToLoad) {
  const fs::path file = scratch() / "stages.md";
  const auto r = vp({"--plugin-path", (scratch() / "no-such-folder").string(), "describe", "--all", "--format",
                     "markdown", "-o", file.string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("no-such-folder"));
  EXPECT_THAT(r.err, HasSubstr("no stage reference written"));
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(CliTest, DescribeNeedsAStageOrAllButNotBoth) {
  const auto both = vp({"describe", "image.canny", "--all"});
  EXPECT_EQ(both.exit_code, 2) << show(both);
  const auto neither = vp({"describe", "--format", "markdown"});
  EXPECT_EQ(neither.exit_code, 2) << show(neither);
  EXPECT_THAT(neither.err, HasSubstr("--all"));
  // Markdown is describe's alone.
  const auto validate = vp({"validate", data("small.yaml"), "--format", "markdown"});
  EXPECT_EQ(validate.exit_code, 2) << show(validate);
}

// --- graph --------------------------------------------------------------------------------------

TEST_F(CliTest, GraphPrintsDotWithEveryEdge) {
  const auto r = vp({"graph", data("small.yaml")});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr("digraph \"cli-small\" {"));
  EXPECT_THAT(r.out, HasSubstr("\"camera\" -> \"edges\" [label=\"image->image\"];"));
  EXPECT_THAT(r.out, HasSubstr("\"edges\" -> \"stats\" [label=\"image->image\"];"));
  EXPECT_THAT(r.out, HasSubstr("\"stats\" -> \"table\" [label=\"metrics->metrics\"];"));
  EXPECT_THAT(r.out, HasSubstr("\"camera\" [label=\"camera\\nio.image_sequence\", shape=invhouse"));
  EXPECT_THAT(r.out, HasSubstr("\"table\" [label=\"table\\nio.metrics_writer\", shape=house"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '>'), 3 + 3);  // 3 edges, each "->" twice
}

TEST_F(CliTest, GraphWritesDotAndSvgFiles) {
  const auto stdout_dot = vp({"graph", data("small.yaml")}).out;
  const fs::path dot_file = scratch() / "g.dot";
  const auto r = vp({"graph", data("small.yaml"), "-o", dot_file.string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_EQ(read_text(dot_file), stdout_dot);

  const fs::path svg_file = scratch() / "g.svg";
  const auto svg = vp({"graph", data("small.yaml"), "-o", svg_file.string()});
  if (visionpipe::cli_test::run_process("/bin/sh", {"-c", "command -v dot"}).exit_code == 0) {
    ASSERT_EQ(svg.exit_code, 0) << show(svg);
    EXPECT_THAT(read_text(svg_file), HasSubstr("<svg"));
  } else {
    EXPECT_EQ(svg.exit_code, 1) << show(svg);
    EXPECT_THAT(svg.err, HasSubstr("graphviz"));
    EXPECT_FALSE(fs::exists(svg_file));
  }
}

TEST_F(CliTest, GraphOfAnInvalidPipelineFails) {
  const auto r = vp({"graph", data("broken.yaml")});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("[unknown_stage]"));
  EXPECT_TRUE(r.out.empty());
}

// --- schema -------------------------------------------------------------------------------------

TEST_F(CliTest, SchemaDescribesEveryStageAndItsParameters) {
  const auto r = vp({"schema"});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  const json schema = json::parse(r.out);
  EXPECT_EQ(schema.at("$schema"), "http://json-schema.org/draft-07/schema#");
  EXPECT_EQ(schema.at("additionalProperties"), false);
  for (const char* key : {"name", "description", "extends", "remove", "frames", "nodes"})
    EXPECT_TRUE(schema.at("properties").contains(key)) << key;

  const json& node = schema.at("definitions").at("node");
  const auto stage_enum = node.at("properties").at("stage").at("enum").get<std::vector<std::string>>();
  EXPECT_EQ(stage_enum, registry().stage_names());

  const json& per_stage = node.at("allOf");
  ASSERT_EQ(per_stage.size(), registry().stage_names().size());
  for (const json& rule : per_stage) {
    const std::string name = rule.at("if").at("properties").at("stage").at("const");
    const auto* entry = registry().find_stage(name);
    ASSERT_NE(entry, nullptr) << name;
    const json& params = rule.at("then").at("properties").at("params");
    EXPECT_EQ(params.at("additionalProperties"), false);
    EXPECT_EQ(params.at("properties").size(), entry->info.contract.params.size()) << name;
    for (const auto& spec : entry->info.contract.params)
      EXPECT_TRUE(params.at("properties").contains(spec.name)) << name << "." << spec.name;
    const json& inputs = rule.at("then").at("properties").at("inputs");
    EXPECT_EQ(inputs.at("properties").size(), entry->info.contract.inputs.size()) << name;
  }

  // One parameter in full: image.canny's aperture_size.
  const auto canny = std::find_if(per_stage.begin(), per_stage.end(), [](const json& rule) {
    return rule["if"]["properties"]["stage"]["const"] == "image.canny";
  });
  ASSERT_NE(canny, per_stage.end());
  const json& aperture = (*canny)["then"]["properties"]["params"]["properties"]["aperture_size"];
  // An int, or a ${name} variable that validate checks once it is filled in.
  ASSERT_EQ(aperture.at("anyOf").size(), 2u);
  const json& number = aperture.at("anyOf")[0];
  EXPECT_EQ(number.at("type"), "integer");
  EXPECT_EQ(number.at("minimum"), 3);
  EXPECT_EQ(number.at("maximum"), 7);
  EXPECT_EQ(aperture.at("anyOf")[1].at("type"), "string");
  EXPECT_EQ(aperture.at("anyOf")[1].at("pattern"), "\\$\\{[A-Za-z_][A-Za-z0-9_]*\\}");
  EXPECT_EQ(aperture.at("default"), 3);
  EXPECT_THAT(aperture.at("description").get<std::string>(), HasSubstr("odd"));

  const fs::path file = scratch() / "schema.json";
  ASSERT_EQ(vp({"schema", "-o", file.string()}).exit_code, 0);
  EXPECT_EQ(json::parse(read_text(file)), schema);
}

}  // namespace
