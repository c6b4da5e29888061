// Loading pipeline documents: YAML -> PipelineDoc, with `extends`, `remove` and --set overrides.
//
// Only the document's structure is checked here (fields, ids, "node.port" spelling, extends
// chains); stages, parameters and connections are checked against contracts in validate.cpp.
#include "visionpipe/core/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <yaml-cpp/eventhandler.h>

#include "subgraph.hpp"
#include "variables.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::core {

namespace fs = std::filesystem;

namespace {

constexpr const char* kCommandLine = "<command line>";

SourceLoc loc_of(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

// The words for what a YAML node is, for "expected X, got Y" messages. A long text is cut: the
// message names the value, it does not echo a file's content.
std::string node_kind(const YAML::Node& node) {
  constexpr size_t kShown = 40;
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      if (node.Scalar().size() > kShown) return "'" + node.Scalar().substr(0, kShown) + "...' (a text)";
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

// What one pass over the parser's events finds before the text is built into nodes: yaml-cpp
// recurses once per nesting level, and YAML::Load silently drops every document after the first
// and keeps `<<` as an ordinary key (yaml-cpp 0.7 implements no merge keys).
struct DocumentScan {
  struct Problem {
    const char* kind;
    YAML::Mark mark;
    std::string message;
  };
  std::vector<Problem> problems;  // empty: the text may be loaded
  // Where each alias was written, by its path ("/nodes/3"): the loaded node only knows its anchor's place.
  std::unordered_map<std::string, YAML::Mark> alias_marks;
};

class ScanHandler final : public YAML::EventHandler {
 public:
  struct TooDeep {
    YAML::Mark mark;
  };

  ScanHandler(DocumentScan& scan, int documents_seen) : scan_(scan), documents_(documents_seen) {}

  bool second_document_started = false;
  YAML::Mark second_document_mark;

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (documents_++ == 0) return;
    second_document_started = true;
    second_document_mark = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, false, ""); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { leaf(mark, true, ""); }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                const std::string& value) override {
    // "<<" as a plain (untagged, unquoted) key is YAML 1.1's merge key.
    if (tag == "?" && value == "<<" && expecting_key())
      scan_.problems.push_back({kind::kBadStructure, mark,
                                "merge keys ('<<: *anchor') are not supported (YAML 1.2 has none, and "
                                "yaml-cpp would keep '<<' as a plain key): write the keys out, or share "
                                "nodes between files with 'extends'"});
    leaf(mark, false, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, false);
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(mark, true);
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  struct Frame {
    bool is_map = false;
    bool key_next = true;  // maps: the next node is a key
    size_t index = 0;      // sequences: the next item's index
    std::string segment;   // this container's own path segment
  };

  bool expecting_key() const { return !frames_.empty() && frames_.back().is_map && frames_.back().key_next; }

  // The path segment of the node that starts now, and the parent's state moved past it. Keys get
  // no path (only values and items are looked up). Returns false for a key.
  bool next_segment(const std::string& scalar, std::string& segment) {
    if (frames_.empty()) return true;
    Frame& parent = frames_.back();
    if (parent.is_map) {
      const bool is_key = parent.key_next;
      parent.key_next = !parent.key_next;
      if (is_key) {
        last_key_ = scalar;
        return false;
      }
      segment = last_key_;
      return true;
    }
    segment = std::to_string(parent.index++);
    return true;
  }

  std::string path_with(const std::string& segment) const {
    std::string path;
    for (size_t i = 1; i < frames_.size(); ++i) path += "/" + frames_[i].segment;  // [0] is the root
    return frames_.empty() ? path : path + "/" + segment;
  }

  void leaf(const YAML::Mark& mark, bool alias, const std::string& scalar) {
    std::string segment;
    const bool is_value = next_segment(scalar, segment);
    if (alias && is_value) scan_.alias_marks.emplace(path_with(segment), mark);
  }

  void open(const YAML::Mark& mark, bool is_map) {
    if (frames_.size() >= kMaxNesting) throw TooDeep{mark};
    std::string segment;
    if (!next_segment("", segment)) last_key_.clear();
    Frame frame;
    frame.is_map = is_map;
    frame.segment = frames_.empty() ? std::string() : segment;
    frames_.push_back(std::move(frame));
  }

  DocumentScan& scan_;
  std::vector<Frame> frames_;
  std::string last_key_;
  int documents_;
};

// Whether the event pass could find anything in `text`, judged from the characters alone (that
// pass costs a third of loading a large file). It may answer yes for nothing; it answers no only
// when the text has no document marker, no anchor, alias or merge key, and a nesting bound (two
// levels per column of indentation, plus the open flow brackets) within kMaxNesting.
bool may_need_scan(const std::string& text) {
  size_t flow = 0;            // open [ and { outside quotes (never below 0)
  char quote = 0;             // the quote of an open quoted scalar, which may span lines
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    const std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    if (line.size() >= 3 && (line.substr(0, 3) == "---" || line.substr(0, 3) == "...") &&
        (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r'))
      return true;
    size_t column = 0;
    while (column < line.size() && line[column] == ' ') ++column;
    // Compact entries ("- - x", "? x") open a level each on one line.
    while (column + 1 < line.size() && (line[column] == '-' || line[column] == '?') &&
           (line[column + 1] == ' ' || line[column + 1] == '\t')) {
      column += 2;
      while (column < line.size() && line[column] == ' ') ++column;
    }
    if (2 * (column + 1) + 1 + flow > kMaxNesting) return true;
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (quote) {
        if (c == '\\' && quote == '"') ++i;
        else if (c == quote) quote = 0;
        continue;
      }
      const bool token_start = i == 0 || std::strchr(" \t[{,:", line[i - 1]) != nullptr;
      if (c == '#' && token_start) break;  // a comment
      if ((c == '\'' || c == '"') && token_start) quote = c;
      else if ((c == '&' || c == '*') && token_start) return true;
      else if (c == '<' && i + 1 < line.size() && line[i + 1] == '<') return true;
      else if (c == '[' || c == '{') {
        if (++flow > kMaxNesting) return true;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      }
    }
  }
  return false;
}

// One pass over the parser's events: nesting depth (stopped at kMaxNesting, before yaml-cpp
// recurses any deeper), a second document, merge keys, alias places. A syntax error is left for
// YAML::Load to report as it always did.
DocumentScan scan_document(const std::string& text) {
  DocumentScan scan;
  if (!may_need_scan(text)) return scan;
  std::istringstream in(text);
  YAML::Parser parser(in);
  ScanHandler handler(scan, 0);
  try {
    if (!parser.HandleNextDocument(handler)) return scan;
  } catch (const ScanHandler::TooDeep& deep) {
    scan.problems.push_back({kind::kBadStructure, deep.mark,
                             "nesting deeper than " + std::to_string(kMaxNesting) +
                                 " levels (lists and mappings inside each other); a pipeline needs a few"});
    return scan;
  } catch (const YAML::Exception&) {
    scan.problems.clear();  // YAML::Load reports the syntax error
    return scan;
  }
  const std::string one_document =
      "a pipeline file holds one YAML document; everything after this '---' would be ignored";
  // A second pass for what follows; the depth check guards it too, its other findings are dropped.
  DocumentScan rest;
  ScanHandler rest_handler(rest, /*documents_seen=*/1);
  try {
    const bool more = parser.HandleNextDocument(rest_handler);
    if (more || rest_handler.second_document_started)
      scan.problems.push_back({kind::kBadStructure, rest_handler.second_document_mark,
                               "a second YAML document starts here; " + one_document});
  } catch (const ScanHandler::TooDeep&) {
    scan.problems.push_back({kind::kBadStructure, rest_handler.second_document_mark,
                             "a second YAML document starts here; " + one_document});
  } catch (const YAML::Exception& e) {
    scan.problems.push_back({kind::kBadStructure,
                             rest_handler.second_document_started ? rest_handler.second_document_mark : e.mark,
                             "a second YAML document starts here (and is not valid YAML: " + e.msg + "); " +
                                 one_document});
  }
  return scan;
}

// One node as written in one file, before it is merged with what the file extends.
struct WrittenNode {
  NodeDecl decl;
  bool has_stage = false;      // a valid `stage` was written
  bool stage_written = false;  // a `stage` field was written, valid or not (then it was reported)
};

// One stereo pair of a rig file, as for_each sees it (read by Loader::read_rig_pairs).
struct RigPair {
  std::string name, left_name, right_name, calibration;  // calibration: as written, or empty
  size_t left = 0, right = 0;                             // camera indices in rig.cameras
  YAML::Mark mark;
};

class Loader {
 public:
  Loader(std::vector<Diagnostic>& diagnostics, const Variables& variables)
      : diagnostics_(diagnostics), variables_(variables, diagnostics), command_line_variables_(variables) {}

  // The variables the files used; a --var no file declares or uses is reported (a misspelt name
  // would otherwise change nothing, silently). `data` is left alone: one --var data=DIR is given to
  // every pipeline of a compare or sweep, whether it reads data or not.
  std::vector<VariableValue> finish_variables() {
    std::vector<VariableValue> used = variables_.used();
    for (const auto& given : command_line_variables_) {
      const std::string& name = given.first;  // not a structured binding: a lambda captures it (clang 14)
      if (name == "data" || declared_variables_.count(name)) continue;
      if (std::any_of(used.begin(), used.end(), [&name](const VariableValue& v) { return v.name == name; })) continue;
      Diagnostic d;
      d.severity = Severity::kWarning;
      d.kind = kind::kVariable;
      d.loc = {kCommandLine, 0, 0};
      d.key = name;
      d.message = "--var " + name + " is given, but no file of the pipeline declares or uses ${" + name + "}";
      diagnostics_.push_back(std::move(d));
    }
    return used;
  }

  // `display` names the file in diagnostics (as the user spelled it, or joined from an extends);
  // `absolute` is where it really is.
  PipelineDoc load_file(const fs::path& display, const fs::path& absolute) {
    std::string text;
    std::string error;
    if (!read_text(absolute, text, error)) {
      add(kind::kBadStructure, {display.string(), 0, 0}, "", "",
          "cannot read pipeline file '" + display.string() + "': " + error);
      PipelineDoc doc;
      doc.file = absolute;
      return doc;
    }
    return load_text(text, display, absolute);
  }

  PipelineDoc load_text(const std::string& text, const fs::path& display, const fs::path& absolute) {
    chain_.push_back(identity_of(absolute));
    chain_display_.push_back(display.string());
    PipelineDoc doc = parse_document(text, display.string(), absolute);
    chain_.pop_back();
    chain_display_.pop_back();
    return doc;
  }

  void apply_overrides(PipelineDoc& doc, const std::vector<std::string>& overrides);
  void expand_subgraphs(PipelineDoc& doc);

  // A file's own `vars:` first (an extending file's, loaded earlier, win), then every value's
  // ${name} filled in.
  void fill_in_variables(YAML::Node root, const std::string& file, const fs::path& base_dir, bool keep_escapes) {
    if (const YAML::Node& read_only = root; read_only["vars"]) {
      const YAML::Node block = read_only["vars"];
      if (block.IsMap())
        for (const auto& entry : block)
          if (entry.first.IsScalar()) declared_variables_.insert(entry.first.Scalar());
      variables_.declare(block, file, base_dir);
    }
    variables_.substitute(root, file, "vars", keep_escapes);
  }

  static bool read_text(const fs::path& file, std::string& text, std::string& error) {
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      error = "no such file";
      return false;
    }
    if (!fs::is_regular_file(file, ec)) {
      error = "not a regular file";
      return false;
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
      error = "cannot open it for reading";
      return false;
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
    return true;
  }

 private:
  // Two spellings of one file compare equal (for extends loops).
  static fs::path identity_of(const fs::path& file) {
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(file, ec);
    return ec ? file.lexically_normal() : canonical;
  }

  void add(const char* kind, SourceLoc loc, std::string node_id, std::string key, std::string message) {
    Diagnostic d;
    d.kind = kind;
    d.loc = std::move(loc);
    d.node_id = std::move(node_id);
    d.key = std::move(key);
    d.message = std::move(message);
    diagnostics_.push_back(std::move(d));
  }

  std::set<std::string> unusable_for_each_;  // nodes whose for_each over a rig could not be made

  PipelineDoc parse_document(const std::string& text, const std::string& file, const fs::path& absolute);
  PipelineDoc load_base(const YAML::Node& extends_key, const YAML::Node& extends_value,
                        const std::string& file, const fs::path& absolute);
  std::vector<WrittenNode> parse_nodes(const YAML::Node& nodes, const std::string& file,
                                       const fs::path& base_dir, const DocumentScan& scan);
  std::optional<WrittenNode> parse_node(const YAML::Node& node, SourceLoc node_loc, const std::string& file,
                                        const fs::path& base_dir);
  void parse_params(const YAML::Node& params, const std::string& file, const fs::path& base_dir,
                    NodeDecl& decl);
  void parse_inputs(const YAML::Node& inputs, const std::string& file, NodeDecl& decl);
  void parse_for_each(const YAML::Node& list, const std::string& file, const fs::path& base_dir, NodeDecl& decl);
  void parse_for_each_entry(const YAML::Node& item, const SourceLoc& at, const std::string& file,
                            const fs::path& base_dir, NodeDecl& decl);
  std::optional<std::vector<RigPair>> read_rig_pairs(const YAML::Node& rig_key, const std::string& file,
                                                            const fs::path& base_dir, const std::string& node_id,
                                                            std::string& rig_display, fs::path& rig_dir);
  std::optional<internal::SubgraphDef> load_subgraph(const NodeDecl& node);
  bool read_subgraph_file(const fs::path& absolute, const std::string& display, const SourceLoc& named_at,
                          const std::string& node_id, std::vector<fs::path>& extends_chain,
                          internal::SubgraphDef& def, PipelineDoc& inner);
  void apply_removals(const YAML::Node& remove, const std::string& file, PipelineDoc& doc);
  void parse_profiles(const YAML::Node& key, const YAML::Node& block, const std::string& file,
                      const fs::path& base_dir, ProfilesDecl& out);
  void parse_profile(const std::string& name, const SourceLoc& name_loc, const YAML::Node& settings,
                     const std::string& file, const fs::path& base_dir, ProfilesDecl& out);
  void parse_selector(const YAML::Node& value, const SourceLoc& key_loc, const std::string& file, ProfilesDecl& out);
  void merge_node(WrittenNode written, PipelineDoc& doc, std::unordered_map<std::string, size_t>& position);
  // Suggestions search every candidate; past the diagnostics anyone is shown, they are skipped.
  bool suggestions_wanted() const { return diagnostics_.size() < kMaxListedDiagnostics; }
  bool scalar_string(const YAML::Node& value, const std::string& file, const std::string& node_id,
                     const std::string& key, std::string& out);

  std::vector<Diagnostic>& diagnostics_;
  internal::VariableScope variables_;
  Variables command_line_variables_;
  std::set<std::string> declared_variables_;  // names some file's `vars:` declares
  std::vector<fs::path> chain_;             // files being loaded, outermost first
  std::vector<std::string> chain_display_;  // the same, as named in diagnostics
  SourceLoc extends_loc_;                   // the `extends` that names the file being loaded
};

bool Loader::scalar_string(const YAML::Node& value, const std::string& file,
                           const std::string& node_id, const std::string& key, std::string& out) {
  if (!value.IsScalar()) {
    add(kind::kBadStructure, loc_of(file, value.Mark()), node_id, key,
        "expected a text value, got " + node_kind(value));
    return false;
  }
  out = value.Scalar();
  return true;
}

PipelineDoc Loader::parse_document(const std::string& text, const std::string& file,
                                   const fs::path& absolute) {
  PipelineDoc doc;
  doc.file = absolute;
  const DocumentScan scan = scan_document(text);
  for (const auto& problem : scan.problems) add(problem.kind, loc_of(file, problem.mark), "", "", problem.message);
  if (!scan.problems.empty()) return doc;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    add(kind::kYamlSyntax, loc_of(file, e.mark), "", "", "invalid YAML: " + e.msg);
    return doc;
  }
  if (!root.IsDefined() || root.IsNull()) {
    add(kind::kBadStructure, {file, 1, 1}, "", "",
        "the pipeline file is empty; expected a mapping with 'nodes'");
    return doc;
  }
  // A base that is some other YAML file (a scene, a calibration) is refused as a whole, rather
  // than listing each of its keys as unknown.
  if (chain_.size() > 1) {
    bool has_pipeline_key = false;
    if (root.IsMap())
      for (const auto& entry : root)
        if (entry.first.IsScalar() && (entry.first.Scalar() == "nodes" || entry.first.Scalar() == "extends"))
          has_pipeline_key = true;
    if (!has_pipeline_key) {
      const char* top = root.IsMap() ? "a mapping" : root.IsSequence() ? "a list" : "a text";
      add(kind::kExtends, extends_loc_, "", "extends",
          "'extends' names '" + file + "', which is not a pipeline file: " +
              (root.IsMap() ? std::string("it has no 'nodes' list and extends no other file")
                            : std::string("its top level is ") + top + ", not a mapping with 'nodes'"));
      return doc;
    }
  }

  if (!root.IsMap()) {
    add(kind::kBadStructure, loc_of(file, root.Mark()), "", "",
        "the top level must be a mapping (name, description, extends, remove, nodes), got " +
            node_kind(root));
    return doc;
  }

  if (root["subgraph"]) {
    add(kind::kSubgraph, loc_of(file, root.Mark()), "", "subgraph",
        "'" + file + "' is a subgraph file (it declares 'subgraph:'): a pipeline uses it in a node "
        "(`subgraph: " + fs::path(file).filename().string() + "`); it is not run or validated by itself");
    return doc;
  }
  fill_in_variables(root, file, absolute.parent_path(), /*keep_escapes=*/false);
  static const std::vector<std::string> kTopKeys = {"name", "description", "vars", "extends", "remove", "frames",
                                                     "nodes", "profiles"};
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> fields;  // key -> (key node, value)
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    const SourceLoc key_loc = loc_of(file, entry.first.Mark());
    if (std::find(kTopKeys.begin(), kTopKeys.end(), key) == kTopKeys.end()) {
      add(kind::kUnknownKey, key_loc, "", key,
          with_suggestion("unknown top-level key '" + key +
                              "' (expected name, description, vars, extends, remove, frames, nodes, profiles)",
                          nearest_name(key, kTopKeys)));
      continue;
    }
    if (auto it = fields.find(key); it != fields.end()) {
      add(kind::kBadStructure, key_loc, "", key,
          "'" + key + "' is given twice (first at " + loc_of(file, it->second.first.Mark()).str() + ")");
      continue;
    }
    fields.emplace(key, std::make_pair(entry.first, entry.second));
  }

  bool extends_something = false;
  if (auto it = fields.find("extends"); it != fields.end()) {
    extends_something = true;
    doc = load_base(it->second.first, it->second.second, file, absolute);
    doc.file = absolute;
  }
  if (auto it = fields.find("name"); it != fields.end()) scalar_string(it->second.second, file, "", "name", doc.name);
  if (auto it = fields.find("description"); it != fields.end())
    scalar_string(it->second.second, file, "", "description", doc.description);

  if (auto it = fields.find("remove"); it != fields.end()) apply_removals(it->second.second, file, doc);
  if (auto it = fields.find("frames"); it != fields.end()) {
    // This file's entries replace the base's of the same child; within one file a child written
    // twice stays twice, for validate to report as two parents.
    std::vector<FrameEntry> own = parse_frames_block(it->second.second, file, diagnostics_);
    std::erase_if(doc.frames, [&own](const FrameEntry& base) {
      return std::any_of(own.begin(), own.end(), [&base](const FrameEntry& e) {
        return e.decl.transform.from_frame == base.decl.transform.from_frame;
      });
    });
    for (auto& e : own) doc.frames.push_back(std::move(e));
  }

  const fs::path base_dir = absolute.parent_path();
  if (auto it = fields.find("nodes"); it != fields.end()) {
    std::unordered_map<std::string, size_t> position;  // id -> index in doc.nodes
    for (size_t i = 0; i < doc.nodes.size(); ++i) position.emplace(doc.nodes[i].id, i);
    for (auto& written : parse_nodes(it->second.second, file, base_dir, scan))
      merge_node(std::move(written), doc, position);
  } else if (!extends_something) {
    add(kind::kBadStructure, loc_of(file, root.Mark()), "", "nodes",
        "the pipeline has no 'nodes' list (and extends no other file)");
  }
  if (auto it = fields.find("profiles"); it != fields.end())
    parse_profiles(it->second.first, it->second.second, file, base_dir, doc.profiles);
  return doc;
}

// `profiles:` into `out`, merged over what a base file declared (see pipeline.hpp).
void Loader::parse_profiles(const YAML::Node& key, const YAML::Node& block, const std::string& file,
                            const fs::path& base_dir, ProfilesDecl& out) {
  out.present = true;
  out.loc = loc_of(file, key.Mark());
  if (!block.IsMap()) {
    add(kind::kBadStructure, loc_of(file, block.Mark()), "", "profiles",
        "'profiles' must be a mapping: default, select, and one mapping of node.param: value per profile; got " +
            node_kind(block));
    return;
  }
  std::set<std::string> seen;
  for (const auto& entry : block) {
    const SourceLoc key_loc = loc_of(file, entry.first.Mark());
    const std::string name = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    SourceLoc at = loc_of(file, entry.second.Mark());
    if (at.line == 0) at = key_loc;
    if (!seen.insert(name).second) {
      add(kind::kBadStructure, key_loc, "", name, "'" + name + "' is given twice in 'profiles'");
      continue;
    }
    if (name == "default") {
      if (scalar_string(entry.second, file, "", "default", out.default_profile)) out.default_loc = at;
    } else if (name == "select") {
      parse_selector(entry.second, key_loc, file, out);
    } else if (name.empty() || name.find_first_of(". \t/") != std::string::npos) {
      add(kind::kBadStructure, key_loc, "", name,
          "a profile name must be a non-empty word without dots, slashes or spaces, got '" + name + "'");
    } else {
      parse_profile(name, key_loc, entry.second, file, base_dir, out);
    }
  }
}

void Loader::parse_profile(const std::string& name, const SourceLoc& name_loc, const YAML::Node& settings,
                           const std::string& file, const fs::path& base_dir, ProfilesDecl& out) {
  auto profile = std::find_if(out.profiles.begin(), out.profiles.end(),
                              [&](const ProfileDecl& p) { return p.name == name; });
  if (profile == out.profiles.end()) {
    out.profiles.push_back({name, name_loc, {}});
    profile = std::prev(out.profiles.end());
  }
  if (settings.IsNull()) return;
  if (!settings.IsMap()) {
    add(kind::kBadStructure, loc_of(file, settings.Mark()), "", name,
        "profile '" + name + "' must be a mapping of node.param: value (e.g. rectify.calibration: water.yaml), got " +
            node_kind(settings));
    return;
  }
  // The same `name: value` form as a node's params; then each name split at its dot (ids have none),
  // in file order. ProfileSettings are only ever constructed, never assigned: assigning a
  // YAML::Node to another writes into the node it refers to, which would overwrite the document.
  NodeDecl holder;
  holder.id = name;
  parse_params(settings, file, base_dir, holder);
  std::vector<ProfileSetting> written;
  for (const auto& entry : settings) {
    const std::string target = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    auto parsed = holder.params.find(target);
    if (parsed == holder.params.end()) continue;  // reported by parse_params
    const size_t dot = target.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == target.size() || target.find('.', dot + 1) != std::string::npos) {
      add(kind::kBadStructure, parsed->second.key_loc, "", target,
          "profile '" + name + "': a setting is written node.param (e.g. pair0/rectify.calibration), got '" + target + "'");
      continue;
    }
    written.push_back(ProfileSetting{target.substr(0, dot), target.substr(dot + 1), parsed->second});
    holder.params.erase(parsed);  // a key given twice was reported by parse_params; the first counts
  }
  // A derived file's setting replaces the base's (and moves to the end).
  std::vector<ProfileSetting> merged;
  for (ProfileSetting& kept : profile->settings)
    if (std::none_of(written.begin(), written.end(), [&](const ProfileSetting& s) {
          return s.node == kept.node && s.param == kept.param;
        }))
      merged.push_back(std::move(kept));
  for (ProfileSetting& s : written) merged.push_back(std::move(s));
  profile->settings = std::move(merged);
}

void Loader::parse_selector(const YAML::Node& value, const SourceLoc& key_loc, const std::string& file,
                            ProfilesDecl& out) {
  static const std::vector<std::string> kFields = {"from", "threshold", "hysteresis", "above", "below"};
  if (!value.IsMap()) {
    add(kind::kBadStructure, loc_of(file, value.Mark()), "", "select",
        "'select' must be a mapping {from: node.port, threshold, hysteresis, above, below}, got " + node_kind(value));
    return;
  }
  ProfileSelector selector;
  selector.loc = key_loc;
  bool ok = true;
  NodeDecl holder;  // `from` is read like an input
  holder.id = "select";
  for (const auto& field : value) {
    const std::string name = field.first.IsScalar() ? field.first.Scalar() : std::string();
    const SourceLoc field_loc = loc_of(file, field.first.Mark());
    SourceLoc at = loc_of(file, field.second.Mark());
    if (at.line == 0) at = field_loc;
    const auto number = [&](double& target, SourceLoc& target_loc) {
      try {
        target = field.second.as<double>();
        if (!std::isfinite(target)) throw YAML::Exception(field.second.Mark(), "not finite");
        target_loc = at;
      } catch (const YAML::Exception&) {
        add(kind::kBadStructure, at, "", name, "select: '" + name + "' must be a finite number, got " + node_kind(field.second));
        ok = false;
      }
    };
    if (name == "from") {
      const size_t before = diagnostics_.size();
      if (!field.second.IsScalar()) {
        add(kind::kBadStructure, at, "", name, "select: 'from' names one scalar output, node.port; got " + node_kind(field.second));
      } else {
        YAML::Node inputs;
        inputs["from"] = field.second;
        parse_inputs(inputs, file, holder);
      }
      if (diagnostics_.size() != before) ok = false;
    } else if (name == "threshold") {
      double threshold = 0;
      number(threshold, selector.threshold_loc);
      selector.threshold = threshold;
    } else if (name == "hysteresis") {
      number(selector.hysteresis, selector.hysteresis_loc);
      if (selector.hysteresis < 0) {
        add(kind::kOutOfRange, at, "", name, "select: 'hysteresis' must be 0 or more, got " + readable_number(selector.hysteresis));
        ok = false;
      }
    } else if (name == "above" || name == "below") {
      std::string& target = name == "above" ? selector.above : selector.below;
      if (scalar_string(field.second, file, "", name, target)) (name == "above" ? selector.above_loc : selector.below_loc) = at;
      else ok = false;
    } else {
      add(kind::kUnknownKey, field_loc, "", name,
          with_suggestion("select: unknown field '" + name + "' (expected from, threshold, hysteresis, above, below)",
                          nearest_name(name, kFields)));
      ok = false;
    }
  }
  if (auto from = holder.inputs.find("from"); from != holder.inputs.end()) selector.from = from->second.sources.front();
  const auto missing = [&](bool absent, const char* field, const char* what) {
    if (!absent) return;
    add(kind::kBadStructure, key_loc, "", "select", std::string("select: '") + field + "' is missing (" + what + ")");
    ok = false;
  };
  missing(selector.from.from_node.empty() && ok, "from", "the scalar output it reads, node.port");
  missing(!selector.threshold && ok, "threshold", "a number in the reading's unit");
  missing(selector.above.empty() && ok, "above", "the profile chosen above the threshold");
  missing(selector.below.empty() && ok, "below", "the profile chosen under threshold - hysteresis");
  if (ok) out.selector = std::move(selector);
}

PipelineDoc Loader::load_base(const YAML::Node& extends_key, const YAML::Node& extends_value,
                              const std::string& file, const fs::path& absolute) {
  PipelineDoc empty;
  const SourceLoc key_loc = loc_of(file, extends_key.Mark());
  if (!extends_value.IsScalar() || extends_value.Scalar().empty()) {
    add(kind::kExtends, key_loc, "", "extends",
        "'extends' must name one pipeline file, got " + node_kind(extends_value));
    return empty;
  }
  const fs::path written = extends_value.Scalar();
  const fs::path base_absolute = (absolute.parent_path() / written).lexically_normal();
  const fs::path base_display =
      written.is_absolute() ? written : (fs::path(file).parent_path() / written).lexically_normal();

  const fs::path identity = identity_of(base_absolute);
  if (auto it = std::find(chain_.begin(), chain_.end(), identity); it != chain_.end()) {
    std::string loop;
    for (auto i = static_cast<size_t>(it - chain_.begin()); i < chain_display_.size(); ++i)
      loop += chain_display_[i] + " -> ";
    loop += base_display.string();
    add(kind::kExtends, key_loc, "", "extends", "extends loop: " + loop);
    return empty;
  }
  std::string text;
  std::string error;
  if (!read_text(base_absolute, text, error)) {
    add(kind::kExtends, key_loc, "", "extends",
        "cannot read the base pipeline '" + base_display.string() + "': " + error +
            " (extends is relative to the folder of '" + file + "')");
    return empty;
  }
  extends_loc_ = key_loc;
  return load_text(text, base_display, base_absolute);
}

void Loader::apply_removals(const YAML::Node& remove, const std::string& file, PipelineDoc& doc) {
  if (remove.IsNull()) return;
  if (!remove.IsSequence()) {
    add(kind::kBadStructure, loc_of(file, remove.Mark()), "", "remove",
        "'remove' must be a list of node ids, got " + node_kind(remove));
    return;
  }
  // Ids known before this file's own removals: suggestions come from these.
  std::unordered_set<std::string> inherited;
  for (const auto& n : doc.nodes) inherited.insert(n.id);
  std::unordered_set<std::string> removed;
  for (const auto& item : remove) {
    std::string id;
    if (!scalar_string(item, file, "", "remove", id)) continue;
    if (!inherited.count(id) || removed.count(id)) {
      std::string suggestion;
      if (suggestions_wanted()) {
        std::vector<std::string> ids;
        for (const auto& n : doc.nodes) ids.push_back(n.id);
        suggestion = nearest_name(id, ids);
      }
      add(kind::kDanglingReference, loc_of(file, item.Mark()), id, "remove",
          with_suggestion("'remove' names node '" + id + "', which is not inherited from a base file", suggestion));
      continue;
    }
    removed.insert(id);
  }
  // One pass, not one erase per id.
  std::erase_if(doc.nodes, [&](const NodeDecl& n) { return removed.count(n.id) > 0; });
}

std::vector<WrittenNode> Loader::parse_nodes(const YAML::Node& nodes, const std::string& file,
                                             const fs::path& base_dir, const DocumentScan& scan) {
  std::vector<WrittenNode> out;
  if (nodes.IsNull()) return out;
  if (!nodes.IsSequence()) {
    add(kind::kBadStructure, loc_of(file, nodes.Mark()), "", "nodes",
        "'nodes' must be a list of nodes (each '- id: ...'), got " + node_kind(nodes));
    return out;
  }
  out.reserve(nodes.size());
  std::unordered_map<std::string, SourceLoc> first_seen;
  size_t index = 0;
  for (const auto& node : nodes) {
    // An alias (`- *camera`) is the anchored node itself, marked where the anchor is: name the alias.
    auto alias = scan.alias_marks.find("/nodes/" + std::to_string(index++));
    const bool is_alias = alias != scan.alias_marks.end();
    auto written = parse_node(node, loc_of(file, is_alias ? alias->second : node.Mark()), file, base_dir);
    if (!written) continue;
    const auto& id = written->decl.id;
    if (auto it = first_seen.find(id); it != first_seen.end()) {
      add(kind::kDuplicateId, written->decl.loc, id, "id",
          "node id '" + id + "' is used twice: at " + it->second.str() + " and at " + written->decl.loc.str() +
              " (" + (is_alias ? "an alias of the node anchored at " + loc_of(file, node.Mark()).str() + "; " : "") +
              "ids must be unique within a file)");
      continue;
    }
    first_seen.emplace(id, written->decl.loc);
    out.push_back(std::move(*written));
  }
  return out;
}

std::optional<WrittenNode> Loader::parse_node(const YAML::Node& node, SourceLoc node_loc, const std::string& file,
                                              const fs::path& base_dir) {
  if (!node.IsMap()) {
    add(kind::kBadStructure, node_loc, "", "",
        "a node must be a mapping with id, stage, params, inputs; got " + node_kind(node));
    return std::nullopt;
  }
  static const std::vector<std::string> kNodeFields = {"id", "stage", "params", "inputs", "subgraph", "for_each"};
  std::map<std::string, std::pair<YAML::Node, YAML::Node>> fields;
  struct Pending {
    const char* kind;
    std::string key;
    SourceLoc loc;
    std::string message;
  };
  std::vector<Pending> pending;  // reported once the id is known
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    const SourceLoc key_loc = loc_of(file, entry.first.Mark());
    if (std::find(kNodeFields.begin(), kNodeFields.end(), key) == kNodeFields.end()) {
      pending.push_back({kind::kUnknownKey, key, key_loc,
                         with_suggestion("unknown node field '" + key + "' (expected id, stage, params, inputs, subgraph, for_each)",
                                         nearest_name(key, kNodeFields))});
      continue;
    }
    if (auto it = fields.find(key); it != fields.end()) {
      pending.push_back({kind::kBadStructure, key, key_loc,
                         "'" + key + "' is given twice in one node (first at " +
                             loc_of(file, it->second.first.Mark()).str() + ")"});
      continue;
    }
    fields.emplace(key, std::make_pair(entry.first, entry.second));
  }

  WrittenNode written;
  NodeDecl& decl = written.decl;
  decl.loc = node_loc;
  auto id_field = fields.find("id");
  bool id_ok = false;
  if (id_field == fields.end()) {
    add(kind::kBadStructure, node_loc, "", "id", "this node has no 'id'");
  } else if (scalar_string(id_field->second.second, file, "", "id", decl.id)) {
    const SourceLoc id_loc = loc_of(file, id_field->second.second.Mark());
    if (decl.id.empty()) {
      add(kind::kBadStructure, id_loc, "", "id", "a node id must not be empty");
    } else if (decl.id.find('.') != std::string::npos) {
      // "node.port" and --set "node.key" split at the dot.
      add(kind::kBadStructure, id_loc, decl.id, "id",
          "node id '" + decl.id + "' must not contain '.' (inputs are written 'node.port')");
    } else {
      id_ok = true;
    }
  }
  for (auto& p : pending) add(p.kind, std::move(p.loc), decl.id, std::move(p.key), std::move(p.message));
  if (!id_ok) return std::nullopt;

  if (auto it = fields.find("stage"); it != fields.end()) {
    written.stage_written = true;
    const YAML::Node& value = it->second.second;
    decl.stage_loc = loc_of(file, value.Mark());
    if (scalar_string(value, file, decl.id, "stage", decl.stage)) {
      if (decl.stage.empty())
        add(kind::kBadStructure, decl.stage_loc, decl.id, "stage", "'stage' must not be empty");
      else
        written.has_stage = true;
    }
  }
  if (auto it = fields.find("subgraph"); it != fields.end()) {
    written.stage_written = true;  // a subgraph stands where a stage would
    const YAML::Node& value = it->second.second;
    decl.subgraph_loc = loc_of(file, value.Mark());
    if (fields.count("stage")) {
      add(kind::kBadStructure, decl.subgraph_loc, decl.id, "subgraph",
          "a node has a 'stage' or a 'subgraph', not both");
    } else if (scalar_string(value, file, decl.id, "subgraph", decl.subgraph)) {
      if (decl.subgraph.empty()) add(kind::kBadStructure, decl.subgraph_loc, decl.id, "subgraph", "'subgraph' must name a file");
      decl.subgraph_base_dir = base_dir;
    }
  }
  // Checked once merged: a file that extends another may give an inherited subgraph node new instances.
  if (auto it = fields.find("for_each"); it != fields.end()) parse_for_each(it->second.second, file, base_dir, decl);
  if (auto it = fields.find("params"); it != fields.end()) parse_params(it->second.second, file, base_dir, decl);
  if (auto it = fields.find("inputs"); it != fields.end()) parse_inputs(it->second.second, file, decl);
  return written;
}

namespace {

// `$pair`, `$name`, `$left`, `$right`, `$left_name`, `$right_name`, `$calibration` in `text`
// replaced by the pair's values ($$ is a dollar sign); the first unknown or unset name is returned
// in `unknown`.
std::string with_pair_values(const std::string& text, const RigPair& pair, size_t index, std::string& unknown) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '$') {
      out += text[i];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '$') {
      out += '$';
      ++i;
      continue;
    }
    size_t end = i + 1;
    while (end < text.size() && (std::isalnum(static_cast<unsigned char>(text[end])) || text[end] == '_')) ++end;
    const std::string name = text.substr(i + 1, end - i - 1);
    if (name == "pair") out += std::to_string(index);
    else if (name == "name") out += pair.name;
    else if (name == "left") out += std::to_string(pair.left);
    else if (name == "right") out += std::to_string(pair.right);
    else if (name == "left_name") out += pair.left_name;
    else if (name == "right_name") out += pair.right_name;
    else if (name == "calibration" && !pair.calibration.empty()) out += pair.calibration;
    else {
      if (unknown.empty()) unknown = name;
      out += text.substr(i, end - i);
    }
    i = end - 1;
  }
  return out;
}

// A copy of `node` with every scalar's pair values filled in (marks are not kept: new nodes).
YAML::Node with_pair_values(const YAML::Node& node, const RigPair& pair, size_t index, std::string& unknown) {
  if (node.IsScalar()) return YAML::Node(with_pair_values(node.Scalar(), pair, index, unknown));
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : node) out.push_back(with_pair_values(item, pair, index, unknown));
    return out;
  }
  if (node.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& entry : node)
      out[entry.first.IsScalar() ? entry.first.Scalar() : std::string()] = with_pair_values(entry.second, pair, index, unknown);
    return out;
  }
  return YAML::Node(node);
}

}  // namespace

// The stereo pairs of a rig file (its `rig.cameras` names and `rig.stereo_pairs`, the layout
// sim.scene reads), each checked: a camera named twice, a pair naming an unknown camera or one
// camera twice are errors at the rig file's line. Returns nullopt when the file cannot be used.
std::optional<std::vector<RigPair>> Loader::read_rig_pairs(const YAML::Node& rig_key, const std::string& file,
                                                           const fs::path& base_dir, const std::string& node_id,
                                                           std::string& rig_display, fs::path& rig_dir) {
  const SourceLoc at = loc_of(file, rig_key.Mark());
  if (!rig_key.IsScalar() || rig_key.Scalar().empty()) {
    add(kind::kBadStructure, at, node_id, "for_each", "'for_each.rig' names a rig file; got " + node_kind(rig_key));
    return std::nullopt;
  }
  const fs::path written = rig_key.Scalar();
  const fs::path absolute = (base_dir / written).lexically_normal();
  rig_display = (written.is_absolute() ? written : (fs::path(file).parent_path() / written).lexically_normal()).string();
  rig_dir = absolute.parent_path();
  std::string text, error;
  std::error_code ec;
  constexpr std::uintmax_t kMaxRigBytes = 1u << 20;
  if (read_text(absolute, text, error) && text.size() > kMaxRigBytes) error = "larger than 1 MB";
  if (!error.empty()) {
    add(kind::kMissingFile, at, node_id, "for_each",
        "cannot read rig file '" + rig_display + "': " + error + " (relative to the folder of '" + file + "')");
    return std::nullopt;
  }
  const DocumentScan scan = scan_document(text);
  for (const auto& problem : scan.problems) add(problem.kind, loc_of(rig_display, problem.mark), node_id, "", problem.message);
  if (!scan.problems.empty()) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    add(kind::kYamlSyntax, loc_of(rig_display, e.mark), node_id, "", "invalid YAML: " + e.msg);
    return std::nullopt;
  }
  const YAML::Node rig = root.IsMap() ? root["rig"] : YAML::Node();
  const YAML::Node cameras = rig.IsMap() ? rig["cameras"] : YAML::Node();
  const YAML::Node pairs = rig.IsMap() ? rig["stereo_pairs"] : YAML::Node();
  if (!cameras.IsSequence() || !pairs.IsSequence() || pairs.size() == 0) {
    add(kind::kBadStructure, loc_of(rig_display, root.Mark()), node_id, "for_each",
        "'" + rig_display + "' is not a rig file with stereo pairs: it needs 'rig:' with 'cameras' and 'stereo_pairs'");
    return std::nullopt;
  }
  std::map<std::string, size_t> index_of;
  bool ok = true;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const YAML::Node name = cameras[i].IsMap() ? cameras[i]["name"] : YAML::Node();
    const std::string text_name = name.IsScalar() ? name.Scalar() : "cam" + std::to_string(i);
    if (!index_of.emplace(text_name, i).second) {
      add(kind::kDuplicateId, loc_of(rig_display, (name.IsDefined() ? name : cameras[i]).Mark()), node_id, "for_each",
          "rig file '" + rig_display + "' names camera '" + text_name + "' twice");
      ok = false;
    }
  }
  std::vector<RigPair> out;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const YAML::Node p = pairs[k];
    RigPair pair;
    pair.mark = p.Mark();
    pair.name = "pair" + std::to_string(k);
    auto camera = [&](const char* side, std::string& name_out, size_t& index_out) {
      const YAML::Node n = p.IsMap() ? p[side] : YAML::Node();
      const std::string name = n.IsScalar() ? n.Scalar() : std::string();
      const auto found = index_of.find(name);
      if (found == index_of.end()) {
        std::vector<std::string> names;
        for (const auto& [known, i] : index_of) names.push_back(known);
        add(kind::kDanglingReference, loc_of(rig_display, (n.IsDefined() ? n : p).Mark()), node_id, "for_each",
            with_suggestion("stereo pair " + std::to_string(k) + " of rig file '" + rig_display + "': '" + side +
                                "' names no camera of the rig ('" + name + "')",
                            nearest_name(name, names)));
        ok = false;
        return;
      }
      name_out = name;
      index_out = found->second;
    };
    camera("left", pair.left_name, pair.left);
    camera("right", pair.right_name, pair.right);
    if (p.IsMap() && p["name"] && p["name"].IsScalar()) pair.name = p["name"].Scalar();
    if (p.IsMap() && p["calibration"] && p["calibration"].IsScalar()) {
      // A path in the rig file is relative to the rig file; the instance's parameter, to the pipeline.
      const fs::path calibration = p["calibration"].Scalar();
      pair.calibration = calibration.is_absolute()
                             ? calibration.string()
                             : (rig_dir / calibration).lexically_normal().lexically_relative(base_dir).string();
    }
    if (!pair.left_name.empty() && pair.left_name == pair.right_name) {
      add(kind::kBadStructure, loc_of(rig_display, pair.mark), node_id, "for_each",
          "stereo pair " + std::to_string(k) + " of rig file '" + rig_display + "' uses camera '" + pair.left_name +
              "' as both left and right");
      ok = false;
    }
    out.push_back(std::move(pair));
  }
  if (!ok) return std::nullopt;
  return out;
}

void Loader::parse_for_each(const YAML::Node& list, const std::string& file, const fs::path& base_dir,
                            NodeDecl& decl) {
  // for_each: {rig: rig.yaml, each: {params, inputs}}: one instance per stereo pair of the rig.
  if (list.IsMap()) {
    for (const auto& field : list)
      if (const std::string key = field.first.IsScalar() ? field.first.Scalar() : ""; key != "rig" && key != "each")
        add(kind::kUnknownKey, loc_of(file, field.first.Mark()), decl.id, key,
            with_suggestion("unknown 'for_each' field '" + key + "' (expected rig, each; or a list of {params, inputs})",
                            nearest_name(key, {"rig", "each"})));
    const YAML::Node each = list["each"];
    if (!list["rig"] || !each || !each.IsMap()) {
      add(kind::kBadStructure, loc_of(file, list.Mark()), decl.id, "for_each",
          "'for_each' over a rig needs 'rig: <rig file>' and 'each: {params: ..., inputs: ...}' (with $pair, $left, "
          "$right, $left_name, $right_name, $name, $calibration)");
      return;
    }
    std::string rig_display;
    fs::path rig_dir;
    const auto pairs = read_rig_pairs(list["rig"], file, base_dir, decl.id, rig_display, rig_dir);
    // A rig that cannot be used makes no instance at all (not one unnumbered instance), and what
    // reads its instances is not a second error.
    if (!pairs) {
      unusable_for_each_.insert(decl.id);
      return;
    }
    const SourceLoc template_loc = loc_of(file, each.Mark());
    std::vector<YAML::Node> entries;
    bool refused = false;
    for (size_t k = 0; k < pairs->size(); ++k) {
      std::string unknown;
      entries.push_back(with_pair_values(each, (*pairs)[k], k, unknown));
      refused = refused || !unknown.empty();
      if (!unknown.empty())
        add(kind::kDanglingReference, template_loc, decl.id + std::to_string(k), "for_each",
            "'$" + unknown + "' is not a value of rig file '" + rig_display + "''s stereo pair " + std::to_string(k) +
                " (values: $pair, $name, $left, $right, $left_name, $right_name" +
                ((*pairs)[k].calibration.empty() ? std::string("; the pair gives no calibration)") : ", $calibration)"));
    }
    if (refused) {
      unusable_for_each_.insert(decl.id);
      return;
    }
    for (const YAML::Node& entry : entries) parse_for_each_entry(entry, template_loc, file, base_dir, decl);
    return;
  }
  if (!list.IsSequence() || list.size() == 0) {
    add(kind::kBadStructure, loc_of(file, list.Mark()), decl.id, "for_each",
        "'for_each' must be a non-empty list of {params, inputs}, one per instance; got " + node_kind(list));
    return;
  }
  for (const auto& item : list) parse_for_each_entry(item, loc_of(file, item.Mark()), file, base_dir, decl);
}

// One instance's {params, inputs}. `at` is where it is written; a node made from a rig's pairs has
// no place of its own, so what it says is reported at `at` (its `each` template).
void Loader::parse_for_each_entry(const YAML::Node& item, const SourceLoc& at, const std::string& file,
                                  const fs::path& base_dir, NodeDecl& decl) {
  {
    NodeDecl entry;
    entry.id = decl.id + std::to_string(decl.for_each.size());
    const size_t first_diagnostic = diagnostics_.size();
    if (!item.IsMap()) {
      add(kind::kBadStructure, at, entry.id, "for_each",
          "a 'for_each' entry must be a mapping {params: ..., inputs: ...}; got " + node_kind(item));
    } else {
      for (const auto& field : item) {
        const std::string key = field.first.IsScalar() ? field.first.Scalar() : std::string();
        if (key == "params") {
          parse_params(field.second, file, base_dir, entry);
        } else if (key == "inputs") {
          parse_inputs(field.second, file, entry);
        } else {
          add(kind::kUnknownKey, loc_of(file, field.first.Mark()), entry.id, key,
              with_suggestion("unknown 'for_each' field '" + key + "' (expected params, inputs)",
                              nearest_name(key, {"params", "inputs"})));
        }
      }
    }
    // Generated nodes have no marks: place their settings, and what was said of them, at `at`.
    auto placed = [&](SourceLoc& loc) {
      if (loc.line == 0) loc = at;
    };
    for (auto& [key, setting] : entry.params) {
      placed(setting.loc);
      placed(setting.key_loc);
    }
    for (auto& [port, binding] : entry.inputs) {
      placed(binding.key_loc);
      for (InputSource& source : binding.sources) placed(source.loc);
    }
    for (size_t d = first_diagnostic; d < diagnostics_.size(); ++d) placed(diagnostics_[d].loc);
    decl.for_each.push_back({at, std::move(entry.params), std::move(entry.inputs)});
  }
}

// Replaces every subgraph node by its instances' nodes, then points references to an instance's
// outputs at the inner ports they name.
void Loader::expand_subgraphs(PipelineDoc& doc) {
  for (NodeDecl& n : doc.nodes)
    if (n.subgraph.empty() && !n.for_each.empty()) {
      add(kind::kBadStructure, n.for_each.front().loc, n.id, "for_each",
          "'for_each' makes instances of a subgraph: node '" + n.id + "' needs 'subgraph: file.yaml'" +
              (n.stage.empty() ? "" : " instead of its stage"));
      n.for_each.clear();
    }
  if (std::none_of(doc.nodes.begin(), doc.nodes.end(), [](const NodeDecl& n) { return !n.subgraph.empty(); })) return;
  const internal::Report report = [this](const char* k, SourceLoc loc, std::string id, std::string key, std::string msg) {
    add(k, std::move(loc), std::move(id), std::move(key), std::move(msg));
  };
  std::vector<NodeDecl> expanded;
  std::map<std::string, InputSource> outputs;
  std::map<std::string, std::string> instances;  // id -> subgraph file
  std::set<std::string> failed;                   // instances of a subgraph that could not be read
  for (NodeDecl& node : doc.nodes) {
    if (node.subgraph.empty()) {
      expanded.push_back(std::move(node));
      continue;
    }
    if (unusable_for_each_.count(node.id)) {
      failed.insert(node.id);
      continue;
    }
    const std::optional<internal::SubgraphDef> def = load_subgraph(node);
    std::vector<std::string> ids;
    const std::vector<SubgraphInstance> list = internal::subgraph_instances(node, ids);
    for (size_t k = 0; k < list.size(); ++k) {
      if (!def) {
        failed.insert(ids[k]);
        continue;
      }
      instances.emplace(ids[k], def->file);
      internal::instantiate_subgraph(*def, ids[k], list[k], expanded, outputs, report);
    }
  }
  doc.nodes = std::move(expanded);
  // A node whose rig instances were never made is failed under its own id and its instance ids
  // (id + digits).
  auto is_failed = [&](const std::string& id) {
    if (failed.count(id)) return true;
    const size_t digits = id.find_last_not_of("0123456789") + 1;
    return digits < id.size() && unusable_for_each_.count(id.substr(0, digits)) > 0;
  };
  // What reads an instance that could not be made was reported with it: no second error.
  for (NodeDecl& n : doc.nodes) {
    for (auto& [port, binding] : n.inputs)
      std::erase_if(binding.sources, [&](const InputSource& source) { return is_failed(source.from_node); });
    std::erase_if(n.inputs, [](const auto& entry) { return entry.second.sources.empty(); });
  }
  internal::resolve_subgraph_outputs(doc.nodes, outputs, instances, report);
  std::unordered_map<std::string, SourceLoc> seen;
  for (const NodeDecl& n : doc.nodes)
    if (auto [it, fresh] = seen.emplace(n.id, n.loc); !fresh)
      add(kind::kDuplicateId, n.loc, n.id, "id",
          "node id '" + n.id + "' is used twice: at " + it->second.str() + " and at " + n.loc.str() +
              " (a subgraph instance's nodes are named '<instance>/<node>')");
}

// A subgraph file (and, first, the subgraph file it extends) into its declaration and its nodes,
// merged as a pipeline file's are: an inherited id overrides (its params merged key by key, or
// replaced with the stage), `remove` drops inherited nodes, a new id is appended; the `subgraph`
// block may be left out (the base's), and given, its inputs replace the base's while params and
// outputs are merged by name. Nested subgraphs are expanded by the caller.
bool Loader::read_subgraph_file(const fs::path& absolute, const std::string& display, const SourceLoc& named_at,
                                const std::string& node_id, std::vector<fs::path>& extends_chain,
                                internal::SubgraphDef& def, PipelineDoc& inner) {
  std::string text, error;
  if (!read_text(absolute, text, error)) {
    add(kind::kSubgraph, named_at, node_id, extends_chain.empty() ? "subgraph" : "extends",
        "cannot read subgraph '" + display + "': " + error + " (relative to the folder of '" + named_at.file + "')");
    return false;
  }
  const DocumentScan scan = scan_document(text);
  for (const auto& problem : scan.problems) add(problem.kind, loc_of(display, problem.mark), "", "", problem.message);
  if (!scan.problems.empty()) return false;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    add(kind::kYamlSyntax, loc_of(display, e.mark), "", "", "invalid YAML: " + e.msg);
    return false;
  }
  const bool extends = root.IsMap() && root["extends"];
  if (!root.IsMap() || (!extends && (!root["subgraph"] || !root["nodes"]))) {
    add(kind::kSubgraph, named_at, node_id, extends_chain.empty() ? "subgraph" : "extends",
        "'" + display + "' is not a subgraph file: it needs a 'subgraph' block (inputs, params, outputs) and 'nodes', "
        "or 'extends' naming one");
    return false;
  }
  // `$${` stays for the subgraph's own `$$` expansion to make it `${`.
  fill_in_variables(root, display, absolute.parent_path(), /*keep_escapes=*/true);
  const fs::path base_dir = absolute.parent_path();
  if (extends) {
    const YAML::Node value = root["extends"];
    const SourceLoc at = loc_of(display, value.Mark());
    std::string written;
    if (!scalar_string(value, display, "", "extends", written)) return false;
    const fs::path base_absolute = (base_dir / written).lexically_normal();
    const std::string base_display = fs::path(written).is_absolute()
                                         ? written
                                         : (fs::path(display).parent_path() / written).lexically_normal().string();
    extends_chain.push_back(identity_of(absolute));
    if (std::find(extends_chain.begin(), extends_chain.end(), identity_of(base_absolute)) != extends_chain.end()) {
      add(kind::kExtends, at, "", "extends", "extends loop: '" + display + "' extends '" + base_display +
                                                 "', which extends it again");
      return false;
    }
    if (!read_subgraph_file(base_absolute, base_display, at, "", extends_chain, def, inner)) return false;
  }
  inner.file = absolute;
  static const std::vector<std::string> kTop = {"name", "description", "vars", "extends", "remove", "subgraph", "nodes"};
  for (const auto& entry : root) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
    if (key == "frames")
      add(kind::kFrames, loc_of(display, entry.first.Mark()), node_id, key,
          "a subgraph declares no frames: declare them in the top-level pipeline's 'frames' block, which every "
          "instance sees");
    else if (std::find(kTop.begin(), kTop.end(), key) == kTop.end())
      add(kind::kUnknownKey, loc_of(display, entry.first.Mark()), "", key,
          with_suggestion("unknown top-level key '" + key +
                              "' of a subgraph (expected name, description, extends, remove, subgraph, nodes)",
                          nearest_name(key, kTop)));
  }
  if (const YAML::Node block = root["subgraph"]) {
    if (!block.IsMap()) {
      add(kind::kBadStructure, loc_of(display, block.Mark()), "", "subgraph",
          "'subgraph' must be a mapping with inputs, params, outputs; got " + node_kind(block));
      return false;
    }
    for (const auto& entry : block) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      const YAML::Node& value = entry.second;
      const SourceLoc at = loc_of(display, value.Mark());
      if (key == "inputs") {
        if (!value.IsSequence()) {
          add(kind::kBadStructure, at, "", "inputs", "subgraph 'inputs' must be a list of names, got " + node_kind(value));
          continue;
        }
        def.inputs.clear();
        for (const auto& name : value) {
          std::string text;
          if (scalar_string(name, display, "", "inputs", text)) def.inputs.emplace_back(text, loc_of(display, name.Mark()));
        }
      } else if (key == "params") {
        NodeDecl holder;
        parse_params(value, display, base_dir, holder);
        def.params_loc = at;
        for (auto& [name, setting] : holder.params) {
          if (setting.value.IsNull()) def.params[name] = std::nullopt;
          else def.params[name] = std::move(setting);
        }
      } else if (key == "outputs") {
        NodeDecl holder;
        holder.id = "outputs";
        parse_inputs(value, display, holder);  // the same `name: node.port` form
        for (auto& [name, binding] : holder.inputs) {
          if (binding.sources.size() != 1) {
            add(kind::kBadStructure, binding.key_loc, "", name, "subgraph output '" + name + "' names one inner port");
            continue;
          }
          def.outputs[name] = binding.sources.front();
        }
      } else {
        add(kind::kUnknownKey, loc_of(display, entry.first.Mark()), "", key,
            with_suggestion("unknown subgraph field '" + key + "' (expected inputs, params, outputs)",
                            nearest_name(key, {"inputs", "params", "outputs"})));
      }
    }
  }
  if (const YAML::Node remove = root["remove"]) apply_removals(remove, display, inner);
  if (const YAML::Node nodes = root["nodes"]) {
    std::unordered_map<std::string, size_t> position;
    for (size_t i = 0; i < inner.nodes.size(); ++i) position.emplace(inner.nodes[i].id, i);
    for (auto& w : parse_nodes(nodes, display, base_dir, scan)) merge_node(std::move(w), inner, position);
  }
  return true;
}

std::optional<internal::SubgraphDef> Loader::load_subgraph(const NodeDecl& node) {
  const fs::path written = node.subgraph;
  const fs::path absolute = (node.subgraph_base_dir / written).lexically_normal();
  const std::string display =
      (written.is_absolute() ? written : (fs::path(node.subgraph_loc.file).parent_path() / written).lexically_normal())
          .string();
  const fs::path identity = identity_of(absolute);
  if (std::find(chain_.begin(), chain_.end(), identity) != chain_.end()) {
    std::string loop;
    for (const auto& f : chain_display_) loop += f + " -> ";
    add(kind::kSubgraph, node.subgraph_loc, node.id, "subgraph", "subgraph loop: " + loop + display);
    return std::nullopt;
  }
  internal::SubgraphDef def;
  PipelineDoc inner;
  std::vector<fs::path> extends_chain;
  if (!read_subgraph_file(absolute, display, node.subgraph_loc, node.id, extends_chain, def, inner)) return std::nullopt;
  def.file = display;
  chain_.push_back(identity);
  chain_display_.push_back(display);
  // The outputs ride along as the inputs of a node no file can name (ids have no dots), so that
  // an output naming a nested instance's output is resolved like any reference.
  NodeDecl outputs_node;
  outputs_node.id = ".outputs";
  for (const auto& [name, source] : def.outputs) {
    InputBinding binding;
    binding.sources.push_back(source);
    outputs_node.inputs.emplace(name, std::move(binding));
  }
  inner.nodes.push_back(std::move(outputs_node));
  expand_subgraphs(inner);
  chain_.pop_back();
  chain_display_.pop_back();
  if (!inner.nodes.empty() && inner.nodes.back().id == ".outputs") {
    for (auto& [name, binding] : inner.nodes.back().inputs)
      if (!binding.sources.empty()) def.outputs[name] = binding.sources.front();
    inner.nodes.pop_back();
  }
  for (const auto& [name, source] : def.outputs) {
    const std::string& producer = source.from_node;  // a lambda may not capture a structured binding (clang 14)
    if (std::none_of(inner.nodes.begin(), inner.nodes.end(), [&producer](const NodeDecl& n) { return n.id == producer; }))
      add(kind::kDanglingReference, source.loc, "", name,
          "subgraph output '" + name + "' names node '" + producer + "', which the subgraph does not have");
  }
  def.nodes = std::move(inner.nodes);
  return def;
}

void Loader::parse_params(const YAML::Node& params, const std::string& file, const fs::path& base_dir,
                          NodeDecl& decl) {
  if (params.IsNull()) return;
  if (!params.IsMap()) {
    add(kind::kBadStructure, loc_of(file, params.Mark()), decl.id, "params",
        "'params' must be a mapping of name: value, got " + node_kind(params));
    return;
  }
  for (const auto& entry : params) {
    const SourceLoc key_loc = loc_of(file, entry.first.Mark());
    if (!entry.first.IsScalar()) {
      add(kind::kBadStructure, key_loc, decl.id, "params", "a parameter name must be text");
      continue;
    }
    const std::string key = entry.first.Scalar();
    if (auto it = decl.params.find(key); it != decl.params.end()) {
      add(kind::kBadStructure, key_loc, decl.id, key,
          "parameter '" + key + "' is given twice (first at " + it->second.key_loc.str() + ")");
      continue;
    }
    ParamSetting setting;
    setting.value = entry.second;
    setting.loc = loc_of(file, entry.second.Mark());
    // An empty value (`key:`) has no mark of its own: point at the key.
    if (setting.loc.line == 0) setting.loc = key_loc;
    setting.key_loc = key_loc;
    setting.base_dir = base_dir;
    decl.params.emplace(key, std::move(setting));
  }
}

void Loader::parse_inputs(const YAML::Node& inputs, const std::string& file, NodeDecl& decl) {
  if (inputs.IsNull()) return;
  if (!inputs.IsMap()) {
    add(kind::kBadStructure, loc_of(file, inputs.Mark()), decl.id, "inputs",
        "'inputs' must be a mapping of input port: node.port, got " + node_kind(inputs));
    return;
  }
  for (const auto& entry : inputs) {
    const SourceLoc key_loc = loc_of(file, entry.first.Mark());
    if (!entry.first.IsScalar()) {
      add(kind::kBadStructure, key_loc, decl.id, "inputs", "an input port name must be text");
      continue;
    }
    const std::string port = entry.first.Scalar();
    if (auto it = decl.inputs.find(port); it != decl.inputs.end()) {
      add(kind::kBadStructure, key_loc, decl.id, port,
          "input '" + port + "' is connected twice (first at " + it->second.key_loc.str() + ")");
      continue;
    }
    SourceLoc value_loc = loc_of(file, entry.second.Mark());
    if (value_loc.line == 0) value_loc = key_loc;
    InputBinding binding;
    binding.key_loc = key_loc;
    // Held in an optional: assigning one YAML::Node to another rebinds the node it refers to,
    // which would overwrite the document.
    std::optional<YAML::Node> from;
    if (!entry.second.IsMap()) {
      from.emplace(entry.second);
    } else {
      for (const auto& field : entry.second) {
        const std::string name = field.first.IsScalar() ? field.first.Scalar() : std::string();
        const SourceLoc field_loc = loc_of(file, field.first.Mark());
        SourceLoc at = loc_of(file, field.second.Mark());
        if (at.line == 0) at = field_loc;
        const auto number = [&](auto& out, const char* what) {
          try {
            out = field.second.as<std::remove_reference_t<decltype(*out)>>();
            return true;
          } catch (const YAML::Exception&) {
            add(kind::kBadStructure, at, decl.id, port,
                "input '" + port + "': '" + name + "' must be " + what + ", got " + node_kind(field.second));
            return false;
          }
        };
        if (name == "from") {
          from.emplace(field.second);
          value_loc = at;
        } else if (name == "policy") {
          if (!field.second.IsScalar()) {
            add(kind::kBadStructure, at, decl.id, port, "input '" + port + "': 'policy' must be a name, got " + node_kind(field.second));
            continue;
          }
          binding.policy = field.second.Scalar();
          binding.policy_loc = at;
        } else if (name == "tolerance_ms") {
          if (number(binding.tolerance_ms, "a number of milliseconds")) binding.tolerance_loc = at;
        } else if (name == "queue") {
          if (number(binding.queue, "a whole number of packets")) binding.queue_loc = at;
        } else {
          add(kind::kBadStructure, field_loc, decl.id, port,
              with_suggestion("input '" + port + "': unknown field '" + name + "' (expected from, policy, tolerance_ms, queue)",
                              nearest_name(name, {"from", "policy", "tolerance_ms", "queue"})));
        }
      }
      if (!from) {
        add(kind::kBadStructure, value_loc, decl.id, port, "input '" + port + "' has no 'from: node.port'");
        continue;
      }
    }
    // `node.port`, or `node.port.k` for element k of an array output (a dot, not brackets: `[`
    // would end a YAML flow list or map such as `inputs: {left: scene.image.0}`).
    const auto parse_source = [&](const YAML::Node& value, SourceLoc at) -> std::optional<InputSource> {
      const std::string text = value.IsScalar() ? value.Scalar() : std::string();
      const size_t dot = text.find('.');
      const size_t second = dot == std::string::npos ? dot : text.find('.', dot + 1);
      const std::optional<size_t> element =
          second == std::string::npos ? std::nullopt : parse_element_index(std::string_view(text).substr(second + 1));
      if (!value.IsScalar() || dot == std::string::npos || dot == 0 || dot + 1 == text.size() ||
          second == dot + 1 || (second != std::string::npos && !element)) {
        add(kind::kBadStructure, at, decl.id, port,
            "input '" + port + "' must be written 'node.port' (e.g. 'camera.image'), 'node.port.k' for element k "
            "of an array output (e.g. 'scene.image.0'), a list of them, or {from: node.port, policy: ...}; got " +
                (value.IsScalar() ? "'" + text + "'" : node_kind(value)));
        return std::nullopt;
      }
      return InputSource{text.substr(0, dot), text.substr(dot + 1, second - dot - 1), element, at};
    };
    bool ok = true;
    if (from->IsSequence()) {
      binding.listed = true;
      for (const auto& element : *from) {
        SourceLoc at = loc_of(file, element.Mark());
        if (at.line == 0) at = value_loc;
        if (auto source = parse_source(element, at)) binding.sources.push_back(std::move(*source));
        else ok = false;
      }
      if (ok && binding.sources.empty()) {
        add(kind::kBadStructure, value_loc, decl.id, port, "input '" + port + "' lists no producer");
        ok = false;
      }
    } else if (auto source = parse_source(*from, value_loc)) {
      binding.sources.push_back(std::move(*source));
    } else {
      ok = false;
    }
    if (!ok) continue;
    binding.from_node = binding.sources.front().from_node;
    binding.from_port = binding.sources.front().from_port;
    binding.loc = binding.sources.front().loc;
    decl.inputs.emplace(port, std::move(binding));
  }
}

void Loader::merge_node(WrittenNode written, PipelineDoc& doc, std::unordered_map<std::string, size_t>& position) {
  NodeDecl& own = written.decl;
  auto found = position.find(own.id);
  if (found == position.end()) {
    if (!written.stage_written) {
      std::string message = "node '" + own.id + "' has no 'stage'";
      std::string suggestion;
      if (!doc.nodes.empty()) {
        message += " and overrides no inherited node";
        if (suggestions_wanted()) {
          std::vector<std::string> ids;
          for (const auto& n : doc.nodes) ids.push_back(n.id);
          suggestion = nearest_name(own.id, ids);
        }
      }
      add(kind::kBadStructure, own.loc, own.id, "stage", with_suggestion(message, suggestion));
    }
    // Kept even without a stage, so that its consumers are not also reported as dangling.
    position.emplace(own.id, doc.nodes.size());
    doc.nodes.push_back(std::move(own));
    return;
  }
  NodeDecl& inherited = doc.nodes[found->second];
  if (written.has_stage && own.stage != inherited.stage) {
    // Another stage has other parameters: nothing of the old ones carries over.
    inherited.stage = own.stage;
    inherited.stage_loc = own.stage_loc;
    inherited.loc = own.loc;
    inherited.params = std::move(own.params);
  } else {
    if (written.has_stage) inherited.stage_loc = own.stage_loc;
    for (auto& [key, setting] : own.params) inherited.params[key] = std::move(setting);
  }
  for (auto& [port, binding] : own.inputs) inherited.inputs[port] = std::move(binding);
  if (!own.subgraph.empty()) {
    inherited.stage.clear();
    inherited.subgraph = std::move(own.subgraph);
    inherited.subgraph_loc = own.subgraph_loc;
    inherited.subgraph_base_dir = std::move(own.subgraph_base_dir);
  }
  if (!own.for_each.empty()) inherited.for_each = std::move(own.for_each);
}

void Loader::apply_overrides(PipelineDoc& doc, const std::vector<std::string>& overrides) {
  std::error_code ec;
  fs::path cwd = fs::current_path(ec);
  for (size_t index = 0; index < overrides.size(); ++index) {
    const std::string& text = overrides[index];
    const int line = static_cast<int>(index) + 1;
    auto at = [&](size_t offset) { return SourceLoc{kCommandLine, line, static_cast<int>(offset) + 1}; };
    const std::string usage = "--set expects node.key=value (e.g. match.num_disparities=64), got '" + text + "'";

    const size_t eq = text.find('=');
    if (eq == std::string::npos) {
      add(kind::kBadOverride, at(0), "", "", usage);
      continue;
    }
    const std::string target = text.substr(0, eq);
    const size_t dot = target.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == target.size() ||
        target.find('.', dot + 1) != std::string::npos ||
        target.find_first_of(" \t") != std::string::npos) {
      add(kind::kBadOverride, at(0), "", "", usage);
      continue;
    }
    const std::string node_id = target.substr(0, dot);
    const std::string key = target.substr(dot + 1);
    const std::string value_text = text.substr(eq + 1);
    if (value_text.find_first_not_of(" \t") == std::string::npos) {
      add(kind::kBadOverride, at(eq), node_id, key,
          "--set '" + text + "' has no value after '=' (write '' for an empty text)");
      continue;
    }
    if (const DocumentScan scan = scan_document(value_text); !scan.problems.empty()) {
      add(kind::kBadOverride, at(eq + 1), node_id, key, "--set " + target + ": " + scan.problems.front().message);
      continue;
    }
    YAML::Node value;
    try {
      value = YAML::Load(value_text);
    } catch (const YAML::Exception& e) {
      const size_t column = eq + 1 + (e.mark.is_null() || e.mark.line > 0 ? 0 : e.mark.column);
      add(kind::kBadOverride, at(column), node_id, key,
          "--set '" + text + "': the value is not valid YAML: " + e.msg);
      continue;
    }
    // ${name} in the value; a problem is placed in the --set text, with its node and key.
    const size_t before = diagnostics_.size();
    variables_.substitute(value, kCommandLine, "", /*keep_escapes=*/false);
    if (diagnostics_.size() > before) {
      for (size_t k = before; k < diagnostics_.size(); ++k) {
        const int column = diagnostics_[k].loc.line == 1 ? diagnostics_[k].loc.column - 1 : 0;
        diagnostics_[k].loc = at(eq + 1 + static_cast<size_t>(std::max(column, 0)));
        diagnostics_[k].node_id = node_id;
        diagnostics_[k].key = key;
      }
      continue;
    }
    auto node = std::find_if(doc.nodes.begin(), doc.nodes.end(), [&](const NodeDecl& n) { return n.id == node_id; });
    if (node == doc.nodes.end() && node_id == "profiles" && doc.profiles.present) {
      if (key != "default" || !value.IsScalar()) {
        add(kind::kBadOverride, at(dot + 1), node_id, key,
            "--set '" + text + "': of the profiles, the command line sets only the one in effect first: "
            "profiles.default=NAME");
        continue;
      }
      doc.profiles.default_profile = value.Scalar();
      doc.profiles.default_loc = at(eq + 1);
      continue;
    }
    if (node == doc.nodes.end()) {
      std::string suggestion;
      if (suggestions_wanted()) {
        std::vector<std::string> ids;
        for (const auto& n : doc.nodes) ids.push_back(n.id);
        suggestion = nearest_name(node_id, ids);
      }
      add(kind::kDanglingReference, at(0), node_id, key,
          with_suggestion("--set '" + text + "' names node '" + node_id + "', which the pipeline does not have",
                          suggestion));
      continue;
    }
    ParamSetting setting;
    setting.value = value;
    setting.loc = at(eq + 1);
    setting.key_loc = at(dot + 1);
    setting.base_dir = cwd;
    // Replaced, not assigned: assigning a YAML::Node writes through to the node it refers to, which
    // every instance of a subgraph shares (--set pair0/match.x would set it in pair1 too).
    node->params.erase(key);
    node->params.emplace(key, std::move(setting));
  }
}

fs::path absolute_normal(const fs::path& file) {
  std::error_code ec;
  fs::path abs = fs::absolute(file, ec);
  return (ec ? file : abs).lexically_normal();
}

}  // namespace

std::optional<size_t> parse_element_index(std::string_view text) {
  if (text.empty() || text.size() > 9 || text.find_first_not_of("0123456789") != std::string_view::npos)
    return std::nullopt;
  return std::stoul(std::string(text));
}

std::optional<VariableValue> variable_value(const std::string& name, const Variables& command_line,
                                            std::string& problem) {
  std::vector<Diagnostic> unused;
  return internal::VariableScope(command_line, unused).value_of(name, problem);
}

ParseResult load_pipeline(const fs::path& file, const std::vector<std::string>& overrides,
                          const Variables& variables) {
  ParseResult result;
  Loader loader(result.diagnostics, variables);
  result.doc = loader.load_file(file.lexically_normal(), absolute_normal(file));
  loader.expand_subgraphs(result.doc);
  loader.apply_overrides(result.doc, overrides);
  result.variables = loader.finish_variables();
  return result;
}

ParseResult load_pipeline_string(const std::string& yaml, const fs::path& file,
                                 const std::vector<std::string>& overrides, const Variables& variables) {
  ParseResult result;
  Loader loader(result.diagnostics, variables);
  result.doc = loader.load_text(yaml, file.lexically_normal(), absolute_normal(file));
  loader.expand_subgraphs(result.doc);
  loader.apply_overrides(result.doc, overrides);
  result.variables = loader.finish_variables();
  return result;
}

}  // namespace visionpipe::core
