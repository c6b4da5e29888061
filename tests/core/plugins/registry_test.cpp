// Plugin loading: every way a plugin can fail to load is reported with its file and the loader's
// reason, the rest keeps loading, and a stage keeps its library loaded after the registry is gone.
#include <dlfcn.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>

#include "visionpipe/core/registry.hpp"
#include "visionpipe/visionpipe.hpp"

namespace fs = std::filesystem;
using testing::HasSubstr;
using visionpipe::core::PluginLoadError;
using visionpipe::core::Registry;
using visionpipe::core::default_plugin_dirs;

namespace {

const fs::path kFixtures = VP_TEST_FIXTURE_DIR;

fs::path fixture_dir(const std::string& name) { return kFixtures / name; }
fs::path fixture_file(const std::string& name) {
  return fs::canonical(kFixtures / name / ("visionpipe-test_" + name + ".so"));
}

std::string all_errors(const Registry& r) {
  std::string out;
  for (const PluginLoadError& e : r.errors()) out += e.file.string() + ": " + e.message + "\n";
  return out;
}

bool has_stage(const Registry& r, const std::string& name) { return r.find_stage(name) != nullptr; }

// Sanitizer builds keep every plugin mapped until exit (RTLD_NODELETE, registry.cpp) so that leak
// reports name plugin code; there a released library stays mapped, and the normal build checks
// that releasing the last reference unloads it.
#ifdef VISIONPIPE_SANITIZE
constexpr bool kReleasedLibrariesStayMapped = true;
#else
constexpr bool kReleasedLibrariesStayMapped = false;
#endif

// Is the library at `file` mapped in this process? RTLD_NOLOAD never loads it.
bool library_is_loaded(const fs::path& file) {
  void* handle = ::dlopen(file.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  if (handle == nullptr) return false;
  ::dlclose(handle);  // NOLOAD still took a reference
  return true;
}

// Each broken fixture loaded alone: one error, naming the file and the reason, and no stages.
struct BrokenCase {
  std::string folder;
  fs::path file;  // relative to fixtures/
  std::vector<std::string> reason_parts;
  std::vector<std::string> stages_not_registered;
};

class BrokenPlugin : public testing::TestWithParam<BrokenCase> {};

TEST_P(BrokenPlugin, IsReportedWithFileAndReasonAndRegistersNothing) {
  const BrokenCase& c = GetParam();
  Registry registry;
  const size_t builtin_stage_count = registry.stage_names().size();
  registry.load_directory(fixture_dir(c.folder));

  ASSERT_EQ(registry.errors().size(), 1u) << all_errors(registry);
  const PluginLoadError& error = registry.errors().front();
  const fs::path file = fs::canonical(kFixtures / c.file);
  EXPECT_EQ(error.file, file);
  EXPECT_THAT(error.message, HasSubstr(file.string()));
  for (const std::string& part : c.reason_parts) EXPECT_THAT(error.message, HasSubstr(part));
  for (const std::string& stage : c.stages_not_registered) EXPECT_FALSE(has_stage(registry, stage));
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_EQ(registry.stage_names().size(), builtin_stage_count);
}

INSTANTIATE_TEST_SUITE_P(
    Registry, BrokenPlugin,
    testing::Values(
        BrokenCase{"not_a_library", "not_a_library/visionpipe-not_a_library.so",
                   {"cannot load plugin", "invalid ELF header"}, {}},
        BrokenCase{"no_entry", "no_entry/visionpipe-test_no_entry.so",
                   {"not a visionpipe plugin", "entry symbol 'visionpipe_plugin'"}, {}},
        BrokenCase{"api_999", "api_999/visionpipe-test_api_999.so",
                   {"built for SDK API 999, this visionpipe has API " +
                    std::to_string(visionpipe::kApiVersion)},
                   {"future.stage"}},
        BrokenCase{"needs_helper", "needs_helper/visionpipe-test_needs_helper.so",
                   {"libvp_test_missing_helper.so", "cannot open shared object file"},
                   {"test.uses_helper"}},
        BrokenCase{"throws", "throws/visionpipe-test_throws.so",
                   {"plugin 'test_throws'", "failed while registering its stages",
                    "model file 'weights.onnx' not found", "refused"},
                   {"test.thrown_away"}}),
    [](const testing::TestParamInfo<BrokenCase>& info) { return info.param.folder; });

TEST(Registry, KnowsTheSdkPacketTypes) {
  Registry registry;
  for (const char* type :
       {"image", "disparity", "detections", "points3d", "transform", "imu", "metrics", "any"})
    EXPECT_TRUE(registry.knows_packet_type(type)) << type;
  EXPECT_FALSE(registry.knows_packet_type("test.blob"));
  const auto& types = registry.packet_types();
  auto image = std::find_if(types.begin(), types.end(), [](const auto& t) { return t.name == "image"; });
  ASSERT_NE(image, types.end());
  EXPECT_EQ(image->doc, visionpipe::PacketTraits<visionpipe::Image>::kDoc);
}

TEST(Registry, GoodPluginLoadsWithItsStagesAndPacketType) {
  Registry registry;
  registry.load_directory(fixture_dir("good"));
  ASSERT_TRUE(registry.errors().empty()) << all_errors(registry);
  ASSERT_EQ(registry.plugins().size(), 1u);
  const auto& plugin = registry.plugins().front();
  EXPECT_EQ(plugin.name, "test_good");
  EXPECT_EQ(plugin.version, "1.2.3");
  EXPECT_EQ(plugin.api_version, visionpipe::kApiVersion);
  EXPECT_EQ(plugin.file, fixture_file("good"));
  EXPECT_EQ(plugin.stages, (std::vector<std::string>{"test.counter", "test.fails_with_error",
                                                      "test.fails_with_std_exception"}));
  EXPECT_EQ(plugin.packet_types, std::vector<std::string>{"test.blob"});
  EXPECT_TRUE(registry.knows_packet_type("test.blob"));

  const auto* counter = registry.find_stage("test.counter");
  ASSERT_NE(counter, nullptr);
  EXPECT_EQ(counter->plugin_name, "test_good");
  EXPECT_EQ(counter->plugin_file, fixture_file("good"));
  ASSERT_EQ(counter->info.contract.outputs.size(), 1u);
  EXPECT_EQ(counter->info.contract.outputs[0].type, "test.blob");
  ASSERT_EQ(counter->info.contract.params.size(), 1u);
  EXPECT_EQ(counter->info.contract.params[0].name, "start");
  EXPECT_EQ(registry.find_stage("test.nonexistent"), nullptr);
}

TEST(Registry, TestPluginsStayOutOfTheRealPluginFolder) {
  for (const auto& entry : fs::directory_iterator(VISIONPIPE_PLUGIN_DIR))
    EXPECT_THAT(entry.path().filename().string(), testing::Not(HasSubstr("visionpipe-test_")));
}

TEST(Registry, StageKeepsItsLibraryLoadedAfterTheRegistryIsGone) {
  const fs::path file = fixture_file("good");
  ASSERT_FALSE(library_is_loaded(file)) << "another test left the good plugin loaded";
  std::shared_ptr<visionpipe::Stage> stage;
  {
    Registry registry;
    registry.load_file(file);
    ASSERT_TRUE(registry.errors().empty()) << all_errors(registry);
    ASSERT_TRUE(library_is_loaded(file));
    stage = registry.create_stage(*registry.find_stage("test.counter"),
                                  visionpipe::ParamValues({{"start", std::int64_t{40}}}));
  }
  // The registry and its reference to the library are gone; the stage's own reference remains,
  // and the stage's code (a virtual call into the plugin, reading the plugin's own counter) works.
  EXPECT_TRUE(library_is_loaded(file));
  const visionpipe::Metrics m = stage->metrics();
  EXPECT_EQ(m.values.at("live_counters_count"), 1.0);
  EXPECT_EQ(m.values.at("next_value"), 40.0);
  // Destroying the stage releases the last reference: the library is unloaded.
  stage.reset();
  EXPECT_EQ(library_is_loaded(file), kReleasedLibrariesStayMapped);
}

TEST(Registry, RegistryAloneUnloadsItsLibraries) {
  const fs::path file = fixture_file("good");
  {
    Registry registry;
    registry.load_file(file);
    ASSERT_TRUE(library_is_loaded(file));
  }
  EXPECT_EQ(library_is_loaded(file), kReleasedLibrariesStayMapped);
}

TEST(Registry, FactoryErrorsPropagateAsVisionpipeError) {
  Registry registry;
  registry.load_directory(fixture_dir("good"));
  ASSERT_TRUE(registry.errors().empty()) << all_errors(registry);
  try {
    registry.create_stage(*registry.find_stage("test.fails_with_error"), {});
    FAIL() << "no exception";
  } catch (const visionpipe::Error& e) {
    EXPECT_STREQ(e.what(), "camera 'left' is not calibrated");
    EXPECT_THAT(e.detail(), HasSubstr("good_plugin.cpp"));
  }
  try {
    registry.create_stage(*registry.find_stage("test.fails_with_std_exception"), {});
    FAIL() << "no exception";
  } catch (const visionpipe::Error& e) {
    // The stage's own message; the executor and the harness put node, stage and plugin before it.
    EXPECT_STREQ(e.what(), "lookup table index 12");
    EXPECT_THAT(e.detail(), HasSubstr("exception of type std::"));
  }
}

TEST(Registry, SecondPluginWithTheSameStageNameIsRefusedWhole) {
  Registry registry;
  registry.load_directories({fixture_dir("good"), fixture_dir("duplicate")}, false);
  ASSERT_EQ(registry.errors().size(), 1u) << all_errors(registry);
  const std::string& message = registry.errors().front().message;
  EXPECT_EQ(registry.errors().front().file, fixture_file("duplicate"));
  EXPECT_THAT(message, HasSubstr("stage 'test.counter' is already registered by plugin 'test_good'"));
  EXPECT_THAT(message, HasSubstr(fixture_file("duplicate").string()));
  EXPECT_THAT(message, HasSubstr(fixture_file("good").string()));
  EXPECT_THAT(message, HasSubstr("whole plugin is refused"));
  // The first owner keeps the name; none of the second plugin's stages are registered.
  EXPECT_EQ(registry.find_stage("test.counter")->plugin_name, "test_good");
  EXPECT_FALSE(has_stage(registry, "test.duplicate_only"));
  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(library_is_loaded(fixture_file("duplicate")), kReleasedLibrariesStayMapped);
}

TEST(Registry, ConflictingPacketTypeAndUnknownPortTypeAreBothReported) {
  Registry registry;
  registry.load_directory(fixture_dir("bad_types"));
  const fs::path file = fixture_file("bad_types");
  ASSERT_EQ(registry.errors().size(), 2u) << all_errors(registry);
  for (const auto& e : registry.errors()) {
    EXPECT_EQ(e.file, file);
    EXPECT_THAT(e.message, HasSubstr(file.string()));
  }
  EXPECT_THAT(registry.errors()[0].message, HasSubstr("packet type 'image'"));
  EXPECT_THAT(registry.errors()[0].message, HasSubstr("a different image type"));
  EXPECT_THAT(registry.errors()[0].message, HasSubstr("already known with another meaning"));
  EXPECT_THAT(registry.errors()[1].message,
              HasSubstr("stage 'test.typo' input port 'frame' has unknown packet type 'imgae'"));
  EXPECT_FALSE(has_stage(registry, "test.typo"));
  // The SDK's meaning of "image" is untouched.
  EXPECT_EQ(std::count_if(registry.packet_types().begin(), registry.packet_types().end(),
                          [](const auto& t) { return t.name == "image"; }),
            1);
}

TEST(Registry, MalformedMetricDeclarationsRefuseThePlugin) {
  Registry registry;
  registry.load_directory(fixture_dir("bad_metrics"));
  // One error per problem, each naming the file and the stage.
  ASSERT_EQ(registry.errors().size(), 2u) << all_errors(registry);
  for (const auto& e : registry.errors()) {
    EXPECT_THAT(e.message, HasSubstr(fixture_file("bad_metrics").string()));
    EXPECT_THAT(e.message, HasSubstr("stage 'test.bad_metrics' declares a bad metric: metric '"));
  }
  EXPECT_THAT(registry.errors()[0].message, HasSubstr("metric 'frame{frame_error_mm'"));
  EXPECT_THAT(registry.errors()[1].message, HasSubstr("metric 'count' is declared twice"));
  EXPECT_FALSE(has_stage(registry, "test.bad_metrics"));
}

TEST(Registry, BrokenPluginsDoNotStopTheOthers) {
  Registry registry;
  registry.load_directories({fixture_dir("not_a_library"), fixture_dir("no_entry"),
                             fixture_dir("api_999"), fixture_dir("needs_helper"),
                             fixture_dir("throws"), fixture_dir("good"), fixture_dir("duplicate"),
                             fixture_dir("bad_types")},
                            false);
  // not_a_library, no_entry, api_999, needs_helper, throws, duplicate: one each; bad_types: two.
  // README.txt and nested/ in the not_a_library folder are not looked at.
  EXPECT_EQ(registry.errors().size(), 8u) << all_errors(registry);
  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.plugins().front().name, "test_good");
  EXPECT_TRUE(has_stage(registry, "test.counter"));
  for (const auto& e : registry.errors())
    EXPECT_THAT(e.message, testing::Not(HasSubstr("nested")));
}

// As GStreamer's plugin scanner: with the probe on, a plugin that segfaults in its registration is
// a load error naming its file and the signal, and the plugins after it still load.
TEST(Registry, PluginThatCrashesWhileRegisteringIsRefusedAndTheOthersLoad) {
  const fs::path crashing = fs::canonical(fs::path(VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR) /
                                          "visionpipe-test_crash_on_register.so");
  Registry registry;
  registry.set_probe_in_child(true);
  registry.load_directories({VISIONPIPE_CRASH_ON_REGISTER_PLUGIN_DIR, fixture_dir("good")}, false);
  ASSERT_EQ(registry.errors().size(), 1u) << all_errors(registry);
  const PluginLoadError& error = registry.errors().front();
  EXPECT_EQ(error.file, crashing);
  EXPECT_THAT(error.message, HasSubstr(crashing.string()));
  EXPECT_THAT(error.message, HasSubstr("crashed while loading or registering its stages"));
  EXPECT_THAT(error.message, HasSubstr("SIGSEGV"));
  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.plugins().front().name, "test_good");
  EXPECT_FALSE(library_is_loaded(crashing)) << "the crashing plugin was loaded into this process";
}

// A plugin that survives the probe loads exactly as without it.
TEST(Registry, ProbedPluginsLoadAsWithoutTheProbe) {
  Registry probed, direct;
  probed.set_probe_in_child(true);
  for (Registry* r : {&probed, &direct})
    r->load_directories({fixture_dir("good"), fixture_dir("throws")}, false);
  EXPECT_EQ(probed.stage_names(), direct.stage_names());
  ASSERT_EQ(probed.errors().size(), direct.errors().size()) << all_errors(probed);
  for (size_t i = 0; i < probed.errors().size(); ++i)
    EXPECT_EQ(probed.errors()[i].message, direct.errors()[i].message);
}

TEST(Registry, SameFileReachedTwiceIsLoadedOnce) {
  const fs::path link_dir = fs::path(testing::TempDir()) / "vp_registry_symlink";
  fs::remove_all(link_dir);
  fs::create_directories(link_dir);
  fs::create_symlink(fixture_file("good"), link_dir / "visionpipe-good-link.so");
  Registry registry;
  registry.load_directories({fixture_dir("good"), link_dir, fixture_dir("good")}, false);
  registry.load_file(fixture_file("good"));
  EXPECT_TRUE(registry.errors().empty()) << all_errors(registry);
  EXPECT_EQ(registry.plugins().size(), 1u);
  fs::remove_all(link_dir);
}

TEST(Registry, MissingFoldersAndFiles) {
  const fs::path missing = kFixtures / "no_such_folder";
  Registry registry;
  registry.load_directories({missing}, true);
  EXPECT_TRUE(registry.errors().empty()) << all_errors(registry);
  registry.load_directories({missing}, false);
  registry.load_directory(missing);
  registry.load_file(missing / "visionpipe-x.so");
  ASSERT_EQ(registry.errors().size(), 3u) << all_errors(registry);
  EXPECT_EQ(registry.errors()[0].message, "plugin folder '" + missing.string() + "' does not exist");
  EXPECT_EQ(registry.errors()[2].message,
            "plugin file '" + (missing / "visionpipe-x.so").string() + "' does not exist");
  registry.load_directory(fixture_file("good"));  // a file where a folder is expected
  ASSERT_EQ(registry.errors().size(), 4u);
  EXPECT_THAT(registry.errors()[3].message, HasSubstr("is not a folder"));
}

visionpipe::StageInfo host_stage(const std::string& name, const std::string& input_type = "image") {
  struct Noop final : visionpipe::Stage {
    void process(visionpipe::ProcessContext&) override {}
  };
  visionpipe::StageInfo info;
  info.name = name;
  info.summary = "host stage";
  info.contract.inputs.push_back({"in", input_type, true, "input"});
  info.create = [](const visionpipe::ParamValues&) { return std::make_unique<Noop>(); };
  return info;
}

TEST(Registry, HostStages) {
  Registry registry;
  registry.add_stage(host_stage("host.sink"));
  ASSERT_TRUE(registry.errors().empty()) << all_errors(registry);
  const auto* entry = registry.find_stage("host.sink");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry->plugin_name, "<host>");
  EXPECT_EQ(entry->library, nullptr);
  EXPECT_NE(registry.create_stage(*entry, {}), nullptr);

  registry.add_stage(host_stage("host.sink"), "my_app");
  registry.add_stage(host_stage("host.typo", "imgae"));
  ASSERT_EQ(registry.errors().size(), 2u) << all_errors(registry);
  EXPECT_THAT(registry.errors()[0].message,
              HasSubstr("'my_app': stage 'host.sink' is already registered by '<host>'"));
  EXPECT_THAT(registry.errors()[1].message,
              HasSubstr("stage 'host.typo' input port 'in' has unknown packet type 'imgae'"));
  EXPECT_FALSE(has_stage(registry, "host.typo"));
  EXPECT_EQ(registry.stage_names(), std::vector<std::string>{"host.sink"});
}

// A runtime profile may set a reconfigurable parameter between frames: the stage must take it.
TEST(Registry, AReconfigurableParameterWithoutAReconfigureHookIsRefused) {
  Registry registry;
  visionpipe::StageInfo info = host_stage("host.tunable");
  visionpipe::ParamSpec gain;
  gain.name = "gain";
  gain.type = visionpipe::ParamType::kDouble;
  gain.default_value = 1.0;
  gain.reconfigurable = true;
  info.contract.params.push_back(gain);
  registry.add_stage(info);
  ASSERT_EQ(registry.errors().size(), 1u) << all_errors(registry);
  EXPECT_THAT(registry.errors()[0].message,
              HasSubstr("stage 'host.tunable' declares parameter 'gain' reconfigurable but defines no "
                        "reconfigure(const OpenContext&, const Params&)"));
  EXPECT_FALSE(has_stage(registry, "host.tunable"));
  info.reconfigure = [](visionpipe::Stage&, const visionpipe::OpenContext&, const visionpipe::ParamValues&) {};
  registry.add_stage(info);
  EXPECT_TRUE(has_stage(registry, "host.tunable")) << all_errors(registry);
}

// Pipelines write `node.port` and `node.port.k`: a port name with a dot could not be connected.
TEST(Registry, PortNamesWithDotsOrSpacesAreRefused) {
  Registry registry;
  for (const char* name : {"left.image", "left image", ""}) {
    visionpipe::StageInfo info = host_stage(std::string("host.port") + std::to_string(std::strlen(name)));
    info.contract.inputs[0].name = name;
    registry.add_stage(std::move(info));
  }
  ASSERT_EQ(registry.errors().size(), 3u) << all_errors(registry);
  EXPECT_THAT(registry.errors()[0].message,
              HasSubstr("declares input port 'left.image': a port name must be non-empty, without dots or spaces"));
  EXPECT_TRUE(registry.stage_names().empty());
}

// A port typed by a parameter (PortSpec::type_param) needs a string parameter of that name and no
// fixed type; a topic (Contract::topics) a string parameter for its name and a port of its side.
TEST(Registry, PortsTypedByAParameterAndTopicsAreCheckedAtRegistration) {
  Registry registry;
  visionpipe::ParamSpec type;
  type.name = "type";
  type.type = visionpipe::ParamType::kString;
  visionpipe::StageInfo good = host_stage("host.generic");
  good.contract.inputs[0] = visionpipe::AnyInputPort{.name = "in", .doc = "d", .type_param = "type"}.spec();
  good.contract.params = {type};
  good.contract.topic(visionpipe::TopicSpec::Role::kPublish, "type", "in");
  registry.add_stage(good);
  EXPECT_TRUE(has_stage(registry, "host.generic")) << all_errors(registry);

  visionpipe::StageInfo bad = host_stage("host.bad_generic");
  bad.contract.inputs[0].type_param = "kind";  // undeclared, and the port keeps its fixed type
  bad.contract.topic(visionpipe::TopicSpec::Role::kSubscribe, "name", "in");  // subscribers emit on outputs
  registry.add_stage(bad);
  ASSERT_EQ(registry.errors().size(), 4u) << all_errors(registry);
  const std::string message = all_errors(registry);
  EXPECT_THAT(message, HasSubstr("input port 'in' takes its type from parameter 'kind', which the stage does not "
                                 "declare as a string"));
  EXPECT_THAT(message, HasSubstr("takes its type from a parameter but declares type 'image' too"));
  EXPECT_THAT(message, HasSubstr("names its topic by parameter 'name', which the stage does not declare as a string"));
  EXPECT_THAT(message, HasSubstr("carries its topic's packets on port 'in', which it does not declare as an output"));
  EXPECT_FALSE(has_stage(registry, "host.bad_generic"));
}

TEST(Registry, PluginStageClashingWithAHostStageIsRefused) {
  Registry registry;
  registry.add_stage(host_stage("test.counter"), "embedding_app");
  registry.load_directory(fixture_dir("good"));
  ASSERT_EQ(registry.errors().size(), 1u) << all_errors(registry);
  EXPECT_THAT(registry.errors()[0].message,
              HasSubstr("stage 'test.counter' is already registered by 'embedding_app'"));
}

// Sets an environment variable for one test and restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = ::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(Registry, DefaultPluginDirs) {
  const fs::path root = fs::path(testing::TempDir()) / "vp_registry_default_dirs";
  fs::remove_all(root);
  fs::create_directories(root / "prefix" / "bin");
  fs::create_directories(root / "prefix" / "lib" / "visionpipe" / "plugins");
  fs::create_directories(root / "extra");
  const fs::path exe = root / "prefix" / "bin" / "visionpipe";
  const fs::path beside = fs::canonical(root / "prefix" / "lib" / "visionpipe" / "plugins");
  const fs::path extra = fs::canonical(root / "extra");
  const fs::path absent = root / "absent";

  {
    ScopedEnv env("VISIONPIPE_PLUGIN_PATH",
                  extra.string() + "::" + absent.string() + ":" + (root / "prefix/../extra").string());
    const auto dirs = default_plugin_dirs(exe);
    ASSERT_GE(dirs.size(), 3u);
    EXPECT_EQ(dirs.front(), beside);  // <exe>/../lib/visionpipe/plugins comes first
    // The user's folders come last, in order, deduplicated; the absent one is kept...
    EXPECT_EQ(dirs[dirs.size() - 2], extra);
    EXPECT_EQ(dirs.back(), absent);
    // ...so that loading it reports the mistake.
    Registry registry;
    registry.load_directories(dirs, false);
    ASSERT_FALSE(registry.errors().empty());
    EXPECT_EQ(registry.errors().back().message,
              "plugin folder '" + absent.string() + "' does not exist");
  }
  {
    // Without the folder beside the executable, it is left out rather than reported.
    fs::remove_all(root / "prefix" / "lib");
    ScopedEnv env("VISIONPIPE_PLUGIN_PATH", "");
    for (const fs::path& dir : default_plugin_dirs(exe))
      EXPECT_NE(dir.string().rfind(root.string(), 0), 0u) << dir;
  }
  fs::remove_all(root);
}

}  // namespace
