// The one-stage test harness (see include/visionpipe/testing/harness.hpp).
//
// Parameters go through the validator's own validate_node_params(), the stage gets the executor's
// own ProcessContext, and what it throws is described as the executor describes it, so a stage
// behaves here exactly as in a pipeline: the same parameter diagnostics, the same checks on what it
// emits (declared port, declared type, one packet per port and frame) and on its metrics' names,
// the same node/stage/plugin/frame failure message.
#include "visionpipe/testing/harness.hpp"

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "../src/executor_context.hpp"
#include "../src/stage_failure.hpp"
#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/metrics.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"
#include "visionpipe/error.hpp"

namespace visionpipe::testing {

namespace {

namespace fs = std::filesystem;

std::string suggestion_for(const std::string& name, const std::vector<std::string>& candidates) {
  const std::string nearest = core::nearest_name(name, candidates);
  return nearest.empty() ? std::string() : "; did you mean " + nearest + "?";
}

// "line 3: " from a YAML mark (1-based), empty when unknown.
std::string where(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {};
  return "line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1) + ": ";
}

// What the diagnostics name as the file: the snippet has none.
constexpr const char* kSnippetName = "harness YAML";

core::SourceLoc loc_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {kSnippetName, 0, 0};
  return {kSnippetName, mark.line + 1, mark.column + 1};
}

std::vector<fs::path> plugin_dirs_for(const HarnessOptions& options, bool& missing_ok) {
  if (!options.plugin_dirs.empty()) {
    missing_ok = false;  // folders the test named must exist
    return options.plugin_dirs;
  }
  missing_ok = true;
  std::vector<fs::path> dirs;
#ifdef VISIONPIPE_BUILD_PLUGIN_DIR
  dirs.emplace_back(VISIONPIPE_BUILD_PLUGIN_DIR);
#endif
  for (auto& d : core::default_plugin_dirs({})) dirs.push_back(std::move(d));
  return dirs;
}

// One registry per distinct folder list, loaded once and never unloaded (deliberately leaked:
// destroying it at exit could unload a plugin before a static holding one of its packets dies).
std::shared_ptr<const core::Registry> registry_for(const std::vector<std::filesystem::path>& dirs,
                                                   bool missing_ok) {
  static std::mutex mutex;
  static auto* cache =
      new std::map<std::pair<std::vector<std::filesystem::path>, bool>, std::shared_ptr<const core::Registry>>();
  std::lock_guard lock(mutex);
  auto& slot = (*cache)[{dirs, missing_ok}];
  if (!slot) {
    auto registry = std::make_shared<core::Registry>();
    registry->load_directories(dirs, missing_ok);
    slot = std::move(registry);
  }
  return slot;
}

}  // namespace

struct StageHarness::Impl {
  // Shared with every harness of the process that searches the same folders (see
  // registry_for): the libraries stay loaded until the process ends, so packets a test keeps after
  // its harness is gone still find their plugin's code.
  std::shared_ptr<const core::Registry> registry;
  const core::StageEntry* entry = nullptr;
  std::string node_id;
  core::NodeDecl decl;  // the node as written (reconfigure() writes over its params)
  HarnessOptions options;
  std::atomic<bool> stop_requested{false};  // what ProcessContext::stop_requested() reports
  std::atomic<bool> end_run_requested{false};  // set by ProcessContext::end_run()
  std::vector<std::string> parameter_warnings;
  FrameTree frames;  // the snippet's `frames:` block: what OpenContext::frames() gives the stage
  std::vector<std::vector<Packet>> queued;    // per contract input, for the next frame
  std::vector<std::vector<Packet>> produced;  // per output slot, every frame's packet
  std::vector<Packet> frame_outputs;          // per output slot, scratch for one frame
  std::unique_ptr<core::internal::StageProcessContext> context;
  std::unique_ptr<core::internal::StageOpenContext> open_context;  // kept until close(), as in a run
  std::shared_ptr<Stage> stage;
  bool opened = false;
  bool closed = false;
  bool ended = false;
  std::uint64_t next_frame = 0;
  std::uint64_t frames_run = 0;

  ~Impl() {
    // A destructor must not throw: a close() failure here has nobody to report to but the log.
    if (opened && !closed) {
      try {
        closed = true;
        stage->close();
      } catch (...) {
        core::internal::log_for_node(node_id, nullptr, LogLevel::kWarning,
                                     "close() failed in the harness destructor: " +
                                         core::internal::describe_current_exception().message);
      }
    }
    stage.reset();
    produced.clear();
    queued.clear();
    frame_outputs.clear();
  }

  // The stage's contract as this node sees it (ports typed by parameters resolved).
  const Contract& contract() const { return node_contract; }
  Contract node_contract;

  int input_index(std::string_view port) const {
    const auto& inputs = contract().inputs;
    for (size_t i = 0; i < inputs.size(); ++i)
      if (inputs[i].name == port) return static_cast<int>(i);
    return -1;
  }

  int output_index(std::string_view port) const {
    const auto& outputs = contract().outputs;
    for (size_t i = 0; i < outputs.size(); ++i)
      if (outputs[i].name == port) return static_cast<int>(i);
    return -1;
  }

  // What the stage threw, as the executor reports it: "node 'n' (stage s, plugin p) failed in
  // process at frame 3: message". A fresh Error made here: the plugin's exception object (and its
  // vtable) stays behind.
  [[noreturn]] void fail(const char* phase, const std::optional<std::uint64_t>& frame,
                         core::internal::CaughtError error) const {
    core::RunFailure f;
    f.node_id = node_id;
    f.stage = entry->info.name;
    f.plugin = entry->plugin_name;
    f.frame_index = frame;
    f.phase = phase;
    f.message = std::move(error.message);
    throw Error(f.str(), std::move(error.detail));
  }

  template <class F>
  void call_stage(const char* phase, const std::optional<std::uint64_t>& frame, F&& f) const {
    try {
      f();
    } catch (...) {
      fail(phase, frame, core::internal::describe_current_exception());
    }
  }

  // open() before the first call, as in a run, and the output layout it sets.
  void open_if_needed() {
    if (opened) return;
    const Contract& c = contract();
    open_context = std::make_unique<core::internal::StageOpenContext>(node_id, options.output_dir, c, &frames, registry.get(),
                                                                         std::vector<const std::atomic<bool>*>{&stop_requested});
    call_stage("open", std::nullopt, [&] { stage->open(*open_context); });
    opened = true;
    // Every element of an array output is kept (a run keeps those the pipeline reads).
    std::vector<std::optional<size_t>> sizes;
    call_stage("open", std::nullopt, [&] { sizes = open_context->output_sizes(); });
    std::vector<size_t> counts;
    for (size_t k = 0; k < c.outputs.size(); ++k) counts.push_back(c.outputs[k].array ? *sizes[k] : 1);
    context->set_output_layout(std::move(counts), sizes);
    produced.assign(context->output_slot_count(), {});
    frame_outputs.assign(context->output_slot_count(), Packet{});
  }
};

namespace {
// A snippet the test wrote, which must be a mapping (`expected` says of what).
YAML::Node load_mapping(const std::string& yaml, const char* expected) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    VP_THROW("harness YAML: line " << e.mark.line + 1 << ", column " << e.mark.column + 1 << ": " << e.msg);
  }
  if (!root.IsMap()) VP_THROW("harness YAML: expected " << expected);
  return root;
}
}  // namespace

StageHarness StageHarness::from_yaml(const std::string& yaml, const HarnessOptions& options) {
  const YAML::Node root = load_mapping(yaml, "a mapping with 'stage' and 'params'");

  std::vector<std::string> problems;
  const std::vector<std::string> top_keys = {"stage", "params", "id", "frames"};
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(top_keys.begin(), top_keys.end(), key) == top_keys.end())
      problems.push_back(where(kv.first) + "unknown key '" + key + "' (keys: stage, params, id, frames)" +
                         suggestion_for(key, top_keys));
  }
  const YAML::Node stage_node = root["stage"];
  if (!stage_node || !stage_node.IsScalar() || stage_node.Scalar().empty()) {
    problems.push_back("'stage' must name a stage, e.g. stage: util.passthrough");
    VP_THROW("harness YAML: " << core::join_names(problems));
  }
  const std::string stage_name = stage_node.Scalar();

  auto impl = std::make_unique<Impl>();
  impl->options = options;
  bool missing_ok = true;
  const auto dirs = plugin_dirs_for(options, missing_ok);
  impl->registry = registry_for(dirs, missing_ok);

  impl->entry = impl->registry->find_stage(stage_name);
  if (!impl->entry) {
    std::ostringstream os;
    os << where(stage_node) << "unknown stage '" << stage_name << "'"
       << suggestion_for(stage_name, impl->registry->stage_names()) << " (plugin folders searched: ";
    for (size_t i = 0; i < dirs.size(); ++i) os << (i ? ", " : "") << dirs[i].string();
    os << ")";
    for (const auto& e : impl->registry->errors()) os << "\n  plugin load error: " << e.message;
    problems.push_back(os.str());
  }
  const YAML::Node id_node = root["id"];
  impl->node_id = id_node && id_node.IsScalar() ? id_node.Scalar() : stage_name;

  ParamValues values;
  if (impl->entry) {
    const YAML::Node params = root["params"];
    if (params && !params.IsNull() && !params.IsMap()) {
      problems.push_back(where(params) + "'params' must be a mapping of parameter names to values");
    } else {
      // The node as a pipeline file would declare it, checked by the validator's own code.
      core::NodeDecl node;
      node.id = impl->node_id;
      node.stage = stage_name;
      node.loc = loc_of(root);
      node.stage_loc = loc_of(stage_node);
      if (params && params.IsMap()) {
        for (const auto& kv : params)
          node.params[kv.first.as<std::string>()] = {kv.second, loc_of(kv.second), loc_of(kv.first), options.base_dir};
      }
      // Every check of `visionpipe validate` but the input-file one: a stage test is about what the
      // stage does with its files (a missing model named at open), which validate would pre-empt;
      // validate's own file check is tested with the validator and the CLI.
      core::NodeParamsResult checked = core::validate_node_params(node, *impl->entry, options.base_dir,
                                                                  options.output_dir, /*check_input_files=*/false);
      for (const core::Diagnostic& d : checked.diagnostics) {
        // Warnings do not stop the stage, as in `visionpipe validate`.
        if (d.severity == core::Severity::kWarning)
          impl->parameter_warnings.push_back(core::format_diagnostic(d));
        else
          problems.push_back(core::format_diagnostic(d));
      }
      values = std::move(checked.values);
      impl->node_contract = core::node_contract(impl->entry->info.contract, values);
      for (const auto* ports : {&impl->node_contract.inputs, &impl->node_contract.outputs})
        for (const PortSpec& port : *ports)
          if (!port.type_param.empty() && !impl->registry->packet_type(port.type))
            problems.push_back("parameter '" + port.type_param + "' (the type of port '" + port.name + "') is '" +
                               port.type + "', which is not a packet type");
      // The pipeline's `frames:` block, as a pipeline file writes it: parsed, checked as a tree,
      // and the stage's frame parameters checked against it.
      std::vector<core::Diagnostic> frame_diagnostics;
      const std::vector<core::FrameEntry> frames =
          root["frames"] ? core::parse_frames_block(root["frames"], kSnippetName, frame_diagnostics)
                         : std::vector<core::FrameEntry>{};
      std::optional<FrameTree> tree = core::validate_frames(frames, frame_diagnostics);
      if (tree && core::has_errors(frame_diagnostics)) tree.reset();
      if (tree && !core::has_errors(checked.diagnostics))
        core::check_frame_params(node, *impl->entry, values, *tree, frame_diagnostics);
      for (const core::Diagnostic& d : frame_diagnostics) problems.push_back(core::format_diagnostic(d));
      if (tree) impl->frames = std::move(*tree);
      impl->decl = std::move(node);
    }
  }
  if (!problems.empty()) {
    std::ostringstream os;
    os << "harness: stage '" << stage_name << "': " << problems.size()
       << (problems.size() == 1 ? " problem" : " problems");
    for (const auto& p : problems) os << "\n  " << p;
    throw Error(os.str());
  }

  impl->call_stage("construct", std::nullopt,
                    [&] { impl->stage = impl->registry->create_stage(*impl->entry, values); });
  if (!impl->stage) impl->fail("construct", std::nullopt, {"the stage factory returned no stage", ""});
  const Contract& contract = impl->contract();
  impl->queued.resize(contract.inputs.size());
  impl->produced.resize(contract.outputs.size());
  impl->frame_outputs.resize(contract.outputs.size());
  impl->context = std::make_unique<core::internal::StageProcessContext>(
      impl->node_id, contract, std::vector<const std::atomic<bool>*>{&impl->stop_requested},
      &impl->end_run_requested);
  return StageHarness(std::move(impl));
}

StageHarness::StageHarness(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
StageHarness::StageHarness(StageHarness&&) noexcept = default;
StageHarness& StageHarness::operator=(StageHarness&&) noexcept = default;
StageHarness::~StageHarness() = default;

void StageHarness::push(std::string_view port, Packet packet) {
  Impl& h = *impl_;
  const auto& inputs = h.contract().inputs;
  const int i = h.input_index(port);
  if (i < 0)
    VP_THROW("harness: stage " << h.entry->info.name << " has no input '" << port << "' (inputs: "
                               << core::join_names(core::port_names(inputs)) << ")"
                               << suggestion_for(std::string(port), core::port_names(inputs)));
  const PortSpec& spec = inputs[static_cast<size_t>(i)];
  if (packet.empty()) VP_THROW("harness: pushed an empty packet to input '" << port << "'");
  if (spec.type != kAnyPacketType && packet.type() != spec.type)
    VP_THROW("harness: input '" << port << "' of stage " << h.entry->info.name << " takes '"
                                << spec.type << "' packets, got '" << packet.type() << "'");
  // A batch (`between`) or an array collects what is pushed; any other input holds one packet.
  auto& queue = h.queued[static_cast<size_t>(i)];
  if (!spec.array && spec.policy.kind != InputPolicy::Kind::kBetween) queue.clear();
  queue.push_back(std::move(packet));
}

bool StageHarness::run_frame() {
  Impl& h = *impl_;
  if (h.closed) VP_THROW("harness: run_frame() after close()");
  if (h.ended) return false;
  const Contract& contract = h.contract();
  const std::uint64_t frame = h.next_frame;
  // Missing required inputs are a mistake in the test; the executor would silently skip the frame.
  for (size_t i = 0; i < contract.inputs.size(); ++i) {
    if (contract.inputs[i].required && h.queued[i].empty())
      VP_THROW("harness: input '" << contract.inputs[i].name << "' is required; push() a packet before run_frame() (frame "
                                  << frame << ")");
  }
  h.open_if_needed();

  // A timed source is called only while it announces a next timestamp, as by the replay clock.
  std::optional<std::int64_t> announced;
  if (contract.is_source() && contract.timed) {
    h.call_stage("process", frame, [&] { announced = h.stage->next_timestamp_ns(); });
    if (!announced) {
      h.ended = true;
      return false;
    }
  }

  std::vector<std::vector<Packet>> inputs(contract.inputs.size());
  std::vector<std::span<const Packet>> input_spans(contract.inputs.size());
  std::int64_t timestamp_ns = 0;
  bool have_timestamp = false;
  for (size_t i = 0; i < contract.inputs.size(); ++i) {
    // Stamped like the executor does: the packets belong to this call; their timestamps are kept.
    for (const Packet& queued : h.queued[i]) {
      inputs[i].push_back(queued.with_frame(frame, queued.timestamp_ns()));
      if (!have_timestamp && contract.inputs[i].policy.triggers()) {
        timestamp_ns = queued.timestamp_ns();
        have_timestamp = true;
      }
    }
    input_spans[i] = inputs[i];
    h.queued[i].clear();
  }
  for (Packet& p : h.frame_outputs) p = Packet{};
  h.context->begin_frame(frame, announced.value_or(timestamp_ns), input_spans.data(), h.frame_outputs.data());
  ++h.next_frame;
  try {
    h.call_stage("process", frame, [&] { h.stage->process(*h.context); });
  } catch (...) {
    h.context->abandon_frame();
    throw;
  }
  h.context->finish_frame();
  if (announced && !h.context->ended_stream() && h.context->timestamp_ns() != *announced)
    h.fail("process", frame,
           {"timed source stamped its packets " + std::to_string(h.context->timestamp_ns()) +
                " ns after announcing " + std::to_string(*announced) + " ns (next_timestamp_ns)",
            ""});
  if (h.context->ended_stream()) {
    h.ended = true;
    return false;
  }
  ++h.frames_run;
  for (size_t i = 0; i < h.frame_outputs.size(); ++i)
    if (!h.frame_outputs[i].empty()) h.produced[i].push_back(std::move(h.frame_outputs[i]));
  return true;
}

const std::vector<Packet>& StageHarness::outputs(std::string_view port) const {
  const Impl& h = *impl_;
  // "image.2": element 2 of an array output, as a pipeline writes it.
  std::string_view name = port;
  std::optional<size_t> element;
  if (const size_t dot = port.find('.'); dot != std::string_view::npos) {
    name = port.substr(0, dot);
    element = core::parse_element_index(port.substr(dot + 1));
    if (!element) VP_THROW("harness: '" << port << "': an element is written 'port.k' with k a whole number");
  }
  const int i = h.output_index(name);
  if (i < 0) {
    const auto names = core::port_names(h.contract().outputs);
    VP_THROW("harness: stage " << h.entry->info.name << " has no output '" << name << "' (outputs: "
                               << core::join_names(names) << ")" << suggestion_for(std::string(name), names));
  }
  const size_t k = static_cast<size_t>(i);
  const PortSpec& spec = h.contract().outputs[k];
  if (spec.array != element.has_value())
    VP_THROW("harness: output '" << name << "' of stage " << h.entry->info.name
                                 << (spec.array ? " is an array: ask for one element, e.g. '" + std::string(name) + ".0'"
                                                : " is not an array: ask for '" + std::string(name) + "'"));
  static const std::vector<Packet> kNone;
  if (!element) return h.opened ? h.produced[h.context->output_first_slot(k)] : kNone;
  const size_t size = h.opened ? h.context->output_array_size(k) : 0;
  if (*element >= size)
    VP_THROW("harness: output '" << name << "' of stage " << h.entry->info.name << " has " << size
                                 << " element" << (size == 1 ? "" : "s")
                                 << (h.opened ? " (set in open())" : " before the first run_frame()") << "; asked for "
                                 << port);
  return h.produced[h.context->output_first_slot(k) + *element];
}

void StageHarness::close() {
  Impl& h = *impl_;
  if (h.closed) return;
  h.closed = true;
  if (h.opened) h.call_stage("close", std::nullopt, [&] { h.stage->close(); });
}

Metrics StageHarness::metrics() const {
  const Impl& h = *impl_;
  if (!h.closed) VP_THROW("harness: metrics() is for after close(), as in a pipeline run");
  Metrics m;
  h.call_stage("metrics", std::nullopt, [&] { m = h.stage->metrics(); });
  // The executor's check: a key the contract does not declare is a failure of the stage.
  const std::string undeclared =
      core::undeclared_metrics_message(h.entry->info.name, h.node_id, h.contract().metrics, m);
  if (!undeclared.empty()) h.fail("metrics", std::nullopt, {undeclared, ""});
  return m;
}

std::uint64_t StageHarness::frames_run() const { return impl_->frames_run; }

const std::vector<std::string>& StageHarness::parameter_warnings() const { return impl_->parameter_warnings; }

void StageHarness::request_stop() { impl_->stop_requested.store(true); }

bool StageHarness::end_run_requested() const { return impl_->end_run_requested.load(); }

void StageHarness::reconfigure(const std::string& params_yaml) {
  Impl& h = *impl_;
  if (h.closed) VP_THROW("harness: reconfigure() after close()");
  const YAML::Node root = load_mapping(params_yaml, "reconfigure() to take a mapping of parameter names to values");
  const auto& params = h.contract().params;
  std::vector<std::string> names, reconfigurable;
  for (const ParamSpec& p : params) {
    names.push_back(p.name);
    if (p.reconfigurable) reconfigurable.push_back(p.name);
  }
  std::vector<std::string> problems;
  core::NodeDecl merged = h.decl;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const auto spec = std::find_if(params.begin(), params.end(), [&](const ParamSpec& p) { return p.name == key; });
    if (spec == params.end()) {
      problems.push_back(where(kv.first) + "stage " + h.entry->info.name + " has no parameter '" + key + "'" +
                         suggestion_for(key, names));
    } else if (!spec->reconfigurable) {
      problems.push_back(where(kv.first) + "parameter '" + key + "' of stage " + h.entry->info.name +
                         " is not reconfigurable (reconfigurable: " + core::join_names(reconfigurable) + ")");
    } else {
      merged.params[key] = {kv.second, loc_of(kv.second), loc_of(kv.first), h.options.base_dir};
    }
  }
  core::NodeParamsResult checked;
  if (problems.empty()) {
    checked = core::validate_node_params(merged, *h.entry, h.options.base_dir, h.options.output_dir,
                                         /*check_input_files=*/false);
    for (const core::Diagnostic& d : checked.diagnostics)
      if (d.severity == core::Severity::kError) problems.push_back(core::format_diagnostic(d));
  }
  if (!problems.empty()) {
    std::ostringstream os;
    os << "harness: reconfigure stage '" << h.entry->info.name << "': " << problems.size()
       << (problems.size() == 1 ? " problem" : " problems");
    for (const auto& p : problems) os << "\n  " << p;
    throw Error(os.str());
  }
  h.open_if_needed();
  h.call_stage("reconfigure", h.next_frame, [&] {
    if (!h.entry->info.reconfigure) throw Error("the stage defines no reconfigure()");
    h.entry->info.reconfigure(*h.stage, *h.open_context, checked.values);
  });
  h.decl = std::move(merged);
}

}  // namespace visionpipe::testing
