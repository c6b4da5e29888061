// `visionpipe schema`: a JSON Schema (draft-07) of the pipeline format with the parameters of every
// installed stage, for editors (yaml-language-server: `# yaml-language-server: $schema=FILE`).
#include <cmath>
#include <cstdint>
#include <iostream>

#include "cli.hpp"

namespace visionpipe::cli {

namespace {

using nlohmann::json;

constexpr const char* kVariablePattern = "\\$\\{[A-Za-z_][A-Za-z0-9_]*\\}";

// The JSON Schema of one parameter value.
json value_schema(const ParamSpec& spec) {
  json element;  // of the value, or of each list element
  bool is_list = false;
  switch (spec.type) {
    case ParamType::kBool: element["type"] = "boolean"; break;
    case ParamType::kInt: element["type"] = "integer"; break;
    case ParamType::kDouble: element["type"] = "number"; break;
    case ParamType::kString:
    case ParamType::kPath:
    case ParamType::kOutputPath: element["type"] = "string"; break;
    case ParamType::kEnum:
      element["type"] = "string";
      element["enum"] = spec.choices;
      break;
    case ParamType::kIntList: element["type"] = "integer"; is_list = true; break;
    case ParamType::kDoubleList: element["type"] = "number"; is_list = true; break;
    case ParamType::kStringList:
    case ParamType::kPathList: element["type"] = "string"; is_list = true; break;
  }
  // Integer bounds as integers, so that an editor shows "minimum: 3", not "3.0".
  const bool integral = spec.type == ParamType::kInt || spec.type == ParamType::kIntList;
  const auto bound = [integral](double value, double rounded) {
    return integral ? json(static_cast<std::int64_t>(rounded)) : json(value);
  };
  if (spec.min) element["minimum"] = bound(*spec.min, std::ceil(*spec.min));
  if (spec.max) element["maximum"] = bound(*spec.max, std::floor(*spec.max));

  // A `${name}` pipeline variable stands for any value until it is filled in (its value is
  // checked then); an enum's or a number's element may be one.
  const bool text_element = element.at("type") == "string" && !element.contains("enum");
  if (!text_element)
    element = json{{"anyOf", {element, {{"type", "string"}, {"pattern", kVariablePattern}}}}};
  json schema = is_list ? json{{"type", "array"}, {"items", element}} : element;
  std::string description = spec.doc;
  if (!spec.unit.empty()) description += " [" + spec.unit + "]";
  for (const auto& c : spec.checks) description += "; " + c.doc;
  if (spec.type == ParamType::kPath || spec.type == ParamType::kPathList)
    description += " (relative to the pipeline file's folder)";
  if (spec.type == ParamType::kOutputPath) description += " (relative to the run's --output folder)";
  if (spec.required) description += " (required)";
  if (spec.reconfigurable) description += " (reconfigurable: runtime profiles may set it)";
  schema["description"] = description;
  if (!spec.required) schema["default"] = param_value_to_json(spec.default_value);
  return schema;
}

// What `params` and `inputs` may hold for one stage.
json stage_constraints(const StageInfo& info) {
  json params = {{"type", "object"},
                 {"description", "parameters of " + info.name},
                 {"properties", json::object()},
                 {"additionalProperties", false}};
  for (const auto& spec : info.contract.params) params["properties"][spec.name] = value_schema(spec);

  json inputs = {{"type", "object"},
                 {"description", "inputs of " + info.name + ": port -> producer 'node.port'"},
                 {"properties", json::object()},
                 {"additionalProperties", false}};
  for (const auto& port : info.contract.inputs) {
    inputs["properties"][port.name] = {
        {"$ref", port.array ? "#/definitions/array_input" : "#/definitions/input"},
        {"description", port.doc + " (" + port.type + (port.required ? ", required" : ", optional") +
                            ", policy " + policy_text(port.policy) + (port.array ? ", array)" : ")")}};
  }
  return {{"if", {{"properties", {{"stage", {{"const", info.name}}}}}, {"required", {"stage"}}}},
          {"then", {{"properties", {{"params", params}, {"inputs", inputs}}}}}};
}

json pipeline_schema(const core::Registry& registry) {
  const std::vector<std::string> stage_names = registry.stage_names();
  json per_stage = json::array();
  for (const auto& name : stage_names) per_stage.push_back(stage_constraints(registry.find_stage(name)->info));

  json node = {
      {"type", "object"},
      {"description", "one stage of the graph"},
      {"required", {"id"}},
      {"properties",
       {{"id", {{"type", "string"}, {"description", "unique node id, used in inputs as 'id.port'"}}},
        {"stage", {{"type", "string"}, {"enum", stage_names},
                   {"description", "registry name of the stage (`visionpipe describe STAGE`); may be "
                                   "left out when overriding a node of the base file"}}},
        {"subgraph", {{"type", "string"},
                      {"description", "a subgraph file (relative to this file) instead of a stage: the node "
                                      "becomes its nodes, ids prefixed '<id>/'"}}},
        {"for_each",
         {{"description", "one subgraph instance per entry (<id>0, <id>1, ...), each adding params and inputs; "
                          "or {rig, each}: one per stereo pair of a rig file, `each` with $pair, $name, $left, "
                          "$right, $left_name, $right_name, $calibration"},
          {"oneOf",
           {{{"type", "array"},
             {"minItems", 1},
             {"items", {{"type", "object"},
                        {"additionalProperties", false},
                        {"properties", {{"params", {{"type", "object"}}}, {"inputs", {{"type", "object"}}}}}}}},
            {{"type", "object"},
             {"additionalProperties", false},
             {"required", {"rig", "each"}},
             {"properties",
              {{"rig", {{"type", "string"}, {"description", "rig file (relative to this file)"}}},
               {"each", {{"type", "object"},
                         {"additionalProperties", false},
                         {"properties", {{"params", {{"type", "object"}}}, {"inputs", {{"type", "object"}}}}}}}}}}}}}},
        {"params", {{"type", "object"}, {"description", "parameter values of the stage"}}},
        {"inputs", {{"type", "object"},
                    {"description", "input port -> producer 'node.port'"},
                    {"additionalProperties", {{"$ref", "#/definitions/array_input"}}}}}}},
      {"additionalProperties", false},
      {"allOf", per_stage}};

  return {
      {"$schema", "http://json-schema.org/draft-07/schema#"},
      {"title", "visionpipe pipeline"},
      {"description", "A vision pipeline: a graph of stages (generated by `visionpipe schema` from the "
                      "installed plugins)"},
      {"type", "object"},
      {"properties",
       {{"name", {{"type", "string"}, {"description", "short name of the pipeline"}}},
        {"description", {{"type", "string"}, {"description", "what the pipeline does"}}},
        {"vars", {{"type", "object"},
                  {"description", "pipeline variables, name: default (null: none); ${name} in a value takes "
                                  "--var name=VALUE, VISIONPIPE_NAME or this default (README \"Variables\")"},
                  {"additionalProperties", {{"type", {"string", "number", "boolean", "null"}}}}}},
        {"extends", {{"type", "string"},
                     {"description", "base pipeline file, relative to this file; nodes here override "
                                     "or extend its nodes"}}},
        {"remove", {{"type", "array"}, {"items", {{"type", "string"}}},
                    {"description", "ids of base nodes to drop"}}},
        {"frames", {{"type", "array"}, {"items", {{"$ref", "#/definitions/frame"}}},
                    {"description", "the frame tree: one entry per child frame (README \"Frame tree\")"}}},
        {"nodes", {{"type", "array"}, {"items", {{"$ref", "#/definitions/node"}}}}},
        {"profiles", {{"$ref", "#/definitions/profiles"}}}}},
      {"additionalProperties", false},
      {"definitions",
       {{"node", node},
        {"profiles",
         {{"type", "object"},
          {"description", "runtime profiles: named sets of reconfigurable parameter values, one in effect at a "
                          "time, chosen between frames by `select` (README, Runtime profiles)"},
          {"required", {"default"}},
          {"properties",
           {{"default", {{"type", "string"}, {"description", "the profile in effect from the first frame"}}},
            {"select",
             {{"type", "object"},
              {"description", "reads a scalar output; the reading of frame N chooses the profile of frames N+1 on"},
              {"required", {"from", "threshold", "above", "below"}},
              {"additionalProperties", false},
              {"properties",
               {{"from", {{"$ref", "#/definitions/reference"}}},
                {"threshold", {{"type", "number"}, {"description", "above it: the `above` profile"}}},
                {"hysteresis", {{"type", "number"}, {"minimum", 0},
                                {"description", "under threshold - hysteresis: the `below` profile; between, "
                                                "the profile stays"}}},
                {"above", {{"type", "string"}}},
                {"below", {{"type", "string"}}}}}}}}},
          {"additionalProperties",
           {{"type", "object"},
            {"description", "one profile: node.param -> value (reconfigurable parameters only; relative paths "
                            "relative to this file)"},
            {"propertyNames", {{"pattern", "^[^.\\s]+\\.[^.\\s]+$"}}}}}}},
        {"frame",
         {{"oneOf",
           {{{"$ref", "#/definitions/frame_edge"}},
            {{"type", "object"},
             {"description", "one frame per camera of a rig file, each its optical frame at the camera's pose"},
             {"required", {"rig"}},
             {"additionalProperties", false},
             {"properties",
              {{"rig", {{"type", "string"}, {"description", "rig file (relative to this file)"}}},
               {"parent", {{"type", "string"}, {"minLength", 1}, {"description", "default body"}}},
               {"prefix", {{"type", "string"}, {"description", "put before each camera's name (a robot's namespace, e.g. r2/)"}}}}}}}}}},
        {"frame_edge",
         {{"type", "object"},
          {"description", "child -> parent: p_parent = R p_child + t; at most one of rpy, rpy_deg, quaternion"},
          {"required", {"child", "parent"}},
          {"additionalProperties", false},
          {"properties",
           {{"child", {{"type", "string"}, {"minLength", 1}}},
            {"parent", {{"type", "string"}, {"minLength", 1}}},
            {"translation", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3},
                             {"description", "metres"}}},
            {"rpy", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3},
                     {"description", "roll, pitch, yaw in radians, R = Rz(yaw) Ry(pitch) Rx(roll)"}}},
            {"rpy_deg", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 3}, {"maxItems", 3},
                         {"description", "roll, pitch, yaw in degrees"}}},
            {"quaternion", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 4}, {"maxItems", 4},
                            {"description", "x, y, z, w; unit length"}}},
            {"dynamic", {{"type", "boolean"}, {"description", "given at run time by a stage (a transform stream)"}}}}}}},
        {"reference", {{"type", "string"},
                       {"pattern", "^[^.\\s]+\\.[^.\\s]+(\\.[0-9]+)?$"},
                       {"description", "an output port of another node: 'node.port', or 'node.port.k' for element k of an array output"}}},
        {"references", {{"type", "array"}, {"minItems", 1}, {"items", {{"$ref", "#/definitions/reference"}}},
                        {"description", "an array input's producers, in order"}}},
        {"input", {{"oneOf", {{{"$ref", "#/definitions/reference"}}, {{"$ref", "#/definitions/input_with_policy"}}}}}},
        {"array_input", {{"oneOf", {{{"$ref", "#/definitions/reference"}}, {{"$ref", "#/definitions/references"}},
                                    {{"$ref", "#/definitions/input_with_policy"}}}}}},
        {"input_with_policy",
         {{"type", "object"},
          {"required", {"from"}},
          {"additionalProperties", false},
          {"description", "a connection with its matching overridden"},
          {"properties",
           {{"from", {{"oneOf", {{{"$ref", "#/definitions/reference"}}, {{"$ref", "#/definitions/references"}}}}}},
            {"policy", {{"enum", {"exact", "nearest", "interpolate", "between", "latest", "once"}},
                        {"description", "how packets are matched to calls (see README, Streams in time)"}}},
            {"tolerance_ms", {{"type", "number"}, {"exclusiveMinimum", 0},
                              {"description", "nearest / interpolate: the largest time difference"}}},
            {"queue", {{"type", "integer"}, {"minimum", 1}, {"maximum", 1000000},
                       {"description", "packets the input may hold while it waits"}}}}}}}}}};
}

}  // namespace

int cmd_schema(const GlobalOptions& global, const SchemaCommand& cmd) {
  const auto registry = load_registry(global);
  print_load_errors(*registry, std::cerr);
  return write_output(pipeline_schema(*registry).dump(2) + "\n", cmd.output);
}

}  // namespace visionpipe::cli
