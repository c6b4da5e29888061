// visionpipe core: the pipeline document, as written in YAML, before validation.
//
// Format (see README "Pipeline YAML reference"):
//   name: static-target-traditional
//   description: one paragraph
//   extends: base.yaml            # optional; relative to this file
//   remove: [node_a]              # optional; drop nodes inherited from the base
//   frames: [...]                 # optional; the static frame tree (FrameEntry below)
//   nodes:
//     - id: match
//       stage: stereo.sgbm
//       params: {num_disparities: 64}
//       inputs: {left: rectify.left, right: rectify.right}
//
// Subgraphs: a node may name a subgraph file instead of a stage; the loader replaces it by the
// file's nodes, ids prefixed with the instance ("pair0/match"), before `--set` is applied:
//     - id: pair0
//       subgraph: stereo_pair.yaml     # relative to this file
//       params: {calibration: pair0.yaml}
//       inputs: {left: scene.image.0, right: scene.image.1}
//     - id: pair                       # instances pair0, pair1, ... (the node's params and inputs
//       subgraph: stereo_pair.yaml     # are shared, each entry adds or overrides)
//       for_each:
//         - {params: {calibration: p0.yaml}, inputs: {left: scene.image.0, right: scene.image.1}}
//         - {params: {calibration: p1.yaml}, inputs: {left: scene.image.2, right: scene.image.3}}
//   A subgraph file declares what it takes and gives, then its nodes:
//     subgraph:
//       inputs: [left, right]                      # every one must be connected
//       params: {calibration: null, num_disparities: 64}   # null: required; else the default
//       outputs: {points: triangulate.points}      # others read `pair0.points`
//     nodes: [...]   # inputs written `input.left`; in a parameter value, $name (the whole
//                    # value, or inside a text: pair_$side.yaml) takes the instance's value;
//                    # $instance is the instance's id, $$ a dollar sign
//   Inner nodes read only `input.<name>` and each other: a subgraph is closed. Nested subgraphs
//   are expanded the same way; a file including itself is an error.
//
// Runtime profiles (README "Runtime profiles"): named sets of `node.param: value` settings, one
// in effect at a time, chosen between frames by a selector reading a scalar output:
//   profiles:
//     default: land                       # in effect from the first frame
//     select: {from: pressure.value, threshold: 1.02, hysteresis: 0.02, above: underwater, below: land}
//     land: {}                            # the nodes' own values
//     underwater:
//       pair0/rectify.calibration: underwater.yaml   # relative to this file
//       pair0/match.uniqueness_ratio: 5
//   `default` and `select` are not profile names. A derived file's block merges into its base's:
//   profile by profile, setting by setting; default and select replace. `--set
//   profiles.default=NAME` starts the run in another profile.
//
// Variables: `${name}` anywhere in a value of a pipeline or subgraph file (and in --set values)
// is filled in as the file is loaded, before anything is checked, so the value is then validated
// like any other (its file must exist, its number be in range). A file may declare names with
// defaults under a top-level `vars:` mapping (`name: value`, null for no default). The value of
// `name` is, first found: `--var name=VALUE` on the command line; the environment variable
// VISIONPIPE_NAME (upper case; for declared names and `data`); the default of the outermost file
// that declares it (a derived file's over its base's); for `data` only, the built-in default
// $XDG_DATA_HOME/visionpipe/data (~/.local/share/visionpipe/data). `data` is the folder of the
// public data sets (share/datasets.yaml): a relative value is taken against where it was given
// (the current directory for --var and the environment). Other variables are text, put in as
// written. `$${` is a literal `${`. A name with no value is an error at the value, with its key.
//
// extends: the base is loaded first (recursively). A node of the derived file whose id exists in
// the base overrides it: a different `stage` replaces stage and params; the same or no `stage`
// merges params key by key; inputs merge port by port. New ids are appended. `--set
// node.key=value` overrides are applied last (value parsed as YAML).
//
// A file holds one YAML document (a second `---` document is an error); merge keys (`<<: *anchor`)
// are refused (YAML 1.2 has none); nesting deeper than kMaxNesting levels is refused before the
// YAML is built into nodes.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "visionpipe/core/diagnostic.hpp"
#include "visionpipe/frames.hpp"

namespace visionpipe::core {

// Lists and mappings inside each other, at most (a pipeline needs about five).
inline constexpr size_t kMaxNesting = 64;

struct ParamSetting {
  YAML::Node value;
  SourceLoc loc;                   // where the value was written
  SourceLoc key_loc;               // where the parameter's name was written
  std::filesystem::path base_dir;  // folder of the file that wrote it (for relative paths)
};

struct InputSource {
  std::string from_node;
  std::string from_port;
  std::optional<size_t> from_element;  // `node.port.k`: element k of an array output
  SourceLoc loc;  // the "node.port" value
};

// One input port's connection(s), as written:
//   port: node.out                      one producer
//   port: node.out[2]                   element 2 of an array output
//   port: [a.out, b.out]                an array input's producers, in order
//   port: {from: node.out, policy: nearest, tolerance_ms: 5, queue: 64}   with overrides
struct InputBinding {
  std::string from_node;  // the first (or only) producer, sources[0]
  std::string from_port;
  SourceLoc loc;          // the first "node.port" value
  SourceLoc key_loc;      // the input port's name
  std::vector<InputSource> sources;  // every producer, in order (one unless written as a list)
  bool listed = false;               // written as a list
  // Overrides of the contract's matching, each with where it was written.
  std::string policy;  // empty: the contract's
  SourceLoc policy_loc;
  std::optional<double> tolerance_ms;
  SourceLoc tolerance_loc;
  std::optional<long long> queue;
  SourceLoc queue_loc;
};

// One `for_each` entry of a subgraph node: what this instance adds to the node's own params and
// inputs.
struct SubgraphInstance {
  SourceLoc loc;
  std::map<std::string, ParamSetting> params;
  std::map<std::string, InputBinding> inputs;
};

struct NodeDecl {
  std::string id;
  std::string stage;
  SourceLoc loc;        // the node's mapping
  SourceLoc stage_loc;  // the stage value
  std::map<std::string, ParamSetting> params;
  std::map<std::string, InputBinding> inputs;  // input port -> producer
  // `subgraph: pair.yaml` instead of a stage: the loader replaces the node by the subgraph's nodes
  // (see load_pipeline), so a loaded document never holds one.
  std::string subgraph;
  SourceLoc subgraph_loc;
  std::filesystem::path subgraph_base_dir;
  std::vector<SubgraphInstance> for_each;
};

// One `node.param: value` of a profile; setting.key_loc is where `node.param` was written.
struct ProfileSetting {
  std::string node;   // a node id as the loaded document has it (an instance's: "pair0/rectify")
  std::string param;
  ParamSetting setting;
};

struct ProfileDecl {
  std::string name;
  SourceLoc loc;  // the name
  std::vector<ProfileSetting> settings;  // in file order
};

// Chooses `above` when a reading is above `threshold`, `below` when it is under threshold -
// hysteresis; in between the profile in effect stays.
struct ProfileSelector {
  InputSource from;  // a scalar output
  std::optional<double> threshold;
  SourceLoc threshold_loc;
  double hysteresis = 0.0;
  SourceLoc hysteresis_loc;
  std::string above, below;
  SourceLoc above_loc, below_loc;
  SourceLoc loc;  // the `select` key
};

struct ProfilesDecl {
  bool present = false;
  SourceLoc loc;  // the `profiles` key
  std::string default_profile;
  SourceLoc default_loc;
  std::optional<ProfileSelector> selector;
  std::vector<ProfileDecl> profiles;  // in file order (base first)
};

// One entry of the `frames:` block (see README "Frame tree"):
//   frames:
//     - {child: pair0, parent: body, translation: [0.1, 0.05, 0], rpy_deg: [-90, 0, -90]}
//     - {child: imu, parent: body, quaternion: [0, 0, 0.7071068, 0.7071068]}   # x, y, z, w
//     - {child: body, parent: world, dynamic: true}    # given at run time by a stage
// translation in metres (default 0); at most one of rpy (radians), rpy_deg, quaternion (default
// identity); roll-pitch-yaw as R = Rz(yaw) Ry(pitch) Rx(roll). A file that extends another
// replaces the base's entry of the same child.
struct FrameEntry {
  TransformDecl decl;  // decl.origin = loc.str()
  SourceLoc loc;       // the entry
};

struct PipelineDoc {
  std::filesystem::path file;  // absolute
  std::string name;
  std::string description;
  std::vector<NodeDecl> nodes;  // in file order (base first)
  ProfilesDecl profiles;
  std::vector<FrameEntry> frames;  // the `frames:` block (base first)
};

// `--var name=value` settings, by name.
using Variables = std::map<std::string, std::string>;

// A variable the files used, with its value and where that came from ("--var data",
// "VISIONPIPE_DATA", "the default at pipelines/x.yaml:3", ...).
struct VariableValue {
  std::string name, value, origin;
};

struct ParseResult {
  PipelineDoc doc;
  std::vector<Diagnostic> diagnostics;  // structural problems only; contracts are checked later
  std::vector<VariableValue> variables;  // every variable used, by name
};

// `overrides` are "node.key=value" strings from --set. What they write carries the SourceLoc
// {"<command line>", line = 1-based index of the override, column = 1-based character in it}, and
// relative paths in them resolve against the current directory (where the shell user typed them).
// The k of `node.port.k` (an element of an array output): a whole number of at most 9 digits.
std::optional<size_t> parse_element_index(std::string_view text);

// A `frames:` block's entries (FrameEntry), each mistake of its form reported through `diagnostics`
// (kind frames) with its file:line:col. The tree itself (two parents, cycles, non-finite values) is
// checked by validate_pipeline. Shared with the one-stage test harness.
std::vector<FrameEntry> parse_frames_block(const YAML::Node& block, const std::string& file,
                                           std::vector<Diagnostic>& diagnostics);

// A variable's value as a pipeline that does not declare it would see it: --var, the environment,
// for `data` the built-in default. Nullopt (and `problem` says why) when it has none.
std::optional<VariableValue> variable_value(const std::string& name, const Variables& command_line,
                                            std::string& problem);

ParseResult load_pipeline(const std::filesystem::path& file,
                          const std::vector<std::string>& overrides = {}, const Variables& variables = {});
ParseResult load_pipeline_string(const std::string& yaml, const std::filesystem::path& file,
                                 const std::vector<std::string>& overrides = {},
                                 const Variables& variables = {});

}  // namespace visionpipe::core
