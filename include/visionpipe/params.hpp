// visionpipe SDK: stage parameters.
//
// A stage declares one parameter struct. Its field initialisers are the defaults; a static
// declare() binds each field to a name with its range, unit and one line of doc:
//
//   struct Params {
//     int num_disparities = 64;
//     std::string mode = "sgbm";
//     static void declare(visionpipe::ParamBinder<Params>& b) {
//       b.field("num_disparities", &Params::num_disparities, "disparity search range")
//           .range(16, 1024).unit("px").check(visionpipe::checks::multiple_of(16));
//       b.field("mode", &Params::mode, "matcher mode").choices({"sgbm", "hh", "3way"});
//     }
//   };
//
// The binder yields the type-erased ParamSpec list the core validates YAML against (and that
// `visionpipe describe` and `visionpipe schema` print), and decodes validated values into a
// Params struct in one place. Values never reach a stage unvalidated.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "visionpipe/error.hpp"

namespace visionpipe {

enum class ParamType {
  kBool,
  kInt,
  kDouble,
  kString,
  kEnum,        // a string from a fixed set of choices
  kPath,        // input file/folder/glob; relative paths resolve against the pipeline file's folder;
                // validate checks it exists (a glob: matches), unless ParamBuilder::may_not_exist()
  kOutputPath,  // output file/folder; relative paths resolve against the run's --output folder
  kIntList,
  kDoubleList,
  kStringList,
  kPathList,    // list of kPath
};

inline const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kEnum: return "enum";
    case ParamType::kPath: return "path";
    case ParamType::kOutputPath: return "output_path";
    case ParamType::kIntList: return "int_list";
    case ParamType::kDoubleList: return "double_list";
    case ParamType::kStringList: return "string_list";
    case ParamType::kPathList: return "path_list";
  }
  return "?";
}

// monostate = no value (a required parameter has no default).
using ParamValue = std::variant<std::monostate, bool, std::int64_t, double, std::string,
                                std::vector<std::int64_t>, std::vector<double>,
                                std::vector<std::string>>;

namespace detail {
struct FormatVisitor {
  std::ostringstream& os;
  void operator()(std::monostate) const { os << "(none)"; }
  void operator()(bool b) const { os << (b ? "true" : "false"); }
  void operator()(std::int64_t i) const { os << i; }
  void operator()(double d) const { os << d; }
  void operator()(const std::string& s) const { os << s; }
  template <class T>
  void operator()(const std::vector<T>& list) const {
    os << '[';
    for (size_t i = 0; i < list.size(); ++i) os << (i ? ", " : "") << list[i];
    os << ']';
  }
};
}  // namespace detail

// Human-readable rendering, as YAML would spell it.
inline std::string format_value(const ParamValue& v) {
  std::ostringstream os;
  std::visit(detail::FormatVisitor{os}, v);
  return os.str();
}

// A check on one value beyond type and range (e.g. "odd"): returns an empty string when the value
// is fine, otherwise what is wrong ("must be odd, got 4").
struct ValueCheck {
  std::string doc;  // shown by describe, e.g. "odd", "multiple of 16"
  std::function<std::string(const ParamValue&)> test;
};

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kString;
  ParamValue default_value;           // monostate when required
  bool required = false;
  std::optional<double> min, max;     // inclusive bounds for numbers (and each list element)
  std::vector<std::string> choices;   // kEnum only
  std::string unit;                   // "px", "mm", "ms", ...; empty when unitless
  std::string doc;                    // one line
  std::vector<ValueCheck> checks;
  // kPath / kPathList: validate checks that the path exists (a glob: matches a file) unless this
  // is set, for inputs an earlier run writes (a trained model).
  bool may_not_exist = false;
  // Former names of this parameter, accepted with a `deprecated` warning (ParamBuilder::deprecated_alias).
  std::vector<std::string> deprecated_aliases;
  // A pipeline's runtime profiles may set it between frames (ParamBuilder::reconfigurable); the
  // stage then takes the new values in reconfigure() (stage.hpp, lifecycle).
  bool reconfigurable = false;
  // kString: the value names a coordinate frame the pipeline's frame tree must have, joined to the
  // node's other frame parameters (ParamBuilder::frame_name); validate checks it against the
  // `frames:` block. Empty: none.
  bool frame_name = false;
};

// Validated parameter values of one node: every declared name present (defaults filled in), paths
// already resolved to absolute paths.
class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(std::map<std::string, ParamValue> values) : values_(std::move(values)) {}

  bool has(const std::string& name) const {
    auto it = values_.find(name);
    return it != values_.end() && !std::holds_alternative<std::monostate>(it->second);
  }
  const ParamValue& at(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) VP_THROW("no parameter named '" << name << "'");
    return it->second;
  }
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  const std::map<std::string, ParamValue>& all() const { return values_; }

 private:
  std::map<std::string, ParamValue> values_;
};

// A problem found by a stage's cross-parameter check, keyed by the parameter it is about. An
// error fails validation; a warning (from ParamBinder::warn_check) is reported with file, line,
// node and key but the pipeline stays valid and runs.
enum class IssueSeverity { kError, kWarning };
struct ParamIssue {
  std::string key;
  std::string message;
  IssueSeverity severity = IssueSeverity::kError;
};

namespace detail {

template <class F>
struct ParamTypeOf;
template <> struct ParamTypeOf<bool> { static constexpr ParamType kType = ParamType::kBool; };
template <> struct ParamTypeOf<int> { static constexpr ParamType kType = ParamType::kInt; };
template <> struct ParamTypeOf<std::int64_t> { static constexpr ParamType kType = ParamType::kInt; };
template <> struct ParamTypeOf<double> { static constexpr ParamType kType = ParamType::kDouble; };
template <> struct ParamTypeOf<float> { static constexpr ParamType kType = ParamType::kDouble; };
template <> struct ParamTypeOf<std::string> { static constexpr ParamType kType = ParamType::kString; };
template <> struct ParamTypeOf<std::vector<int>> { static constexpr ParamType kType = ParamType::kIntList; };
template <> struct ParamTypeOf<std::vector<double>> { static constexpr ParamType kType = ParamType::kDoubleList; };
template <> struct ParamTypeOf<std::vector<std::string>> { static constexpr ParamType kType = ParamType::kStringList; };

template <class F>
ParamValue to_value(const F& f) {
  if constexpr (std::is_same_v<F, bool>) return f;
  else if constexpr (std::is_integral_v<F>) return static_cast<std::int64_t>(f);
  else if constexpr (std::is_floating_point_v<F>) return static_cast<double>(f);
  else if constexpr (std::is_same_v<F, std::string>) return f;
  else if constexpr (std::is_same_v<F, std::vector<int>>) return std::vector<std::int64_t>(f.begin(), f.end());
  else if constexpr (std::is_same_v<F, std::vector<double>>) return f;
  else return f;  // vector<string>
}

template <class F>
F from_value(const ParamValue& v, const std::string& name) {
  try {
    if constexpr (std::is_same_v<F, bool>) return std::get<bool>(v);
    else if constexpr (std::is_integral_v<F>) return static_cast<F>(std::get<std::int64_t>(v));
    else if constexpr (std::is_floating_point_v<F>) {
      if (auto* i = std::get_if<std::int64_t>(&v)) return static_cast<F>(*i);
      return static_cast<F>(std::get<double>(v));
    } else if constexpr (std::is_same_v<F, std::string>) return std::get<std::string>(v);
    else if constexpr (std::is_same_v<F, std::vector<int>>) {
      const auto& l = std::get<std::vector<std::int64_t>>(v);
      return std::vector<int>(l.begin(), l.end());
    } else if constexpr (std::is_same_v<F, std::vector<double>>) {
      if (auto* l = std::get_if<std::vector<std::int64_t>>(&v)) return std::vector<double>(l->begin(), l->end());
      return std::get<std::vector<double>>(v);
    } else return std::get<std::vector<std::string>>(v);
  } catch (const std::bad_variant_access&) {
    VP_THROW("parameter '" << name << "' holds a value of the wrong type: " << format_value(v));
  }
}

}  // namespace detail

// Refines one ParamSpec while a stage declares it.
class ParamBuilder {
 public:
  explicit ParamBuilder(ParamSpec& spec) : spec_(&spec) {}
  ParamBuilder& range(double lo, double hi) { spec_->min = lo; spec_->max = hi; return *this; }
  ParamBuilder& min(double lo) { spec_->min = lo; return *this; }
  ParamBuilder& max(double hi) { spec_->max = hi; return *this; }
  ParamBuilder& unit(std::string u) { spec_->unit = std::move(u); return *this; }
  ParamBuilder& choices(std::vector<std::string> c) {
    spec_->choices = std::move(c);
    spec_->type = ParamType::kEnum;
    return *this;
  }
  // The field is an input path (string) or a list of them: resolved against the pipeline's folder.
  ParamBuilder& path() {
    spec_->type = spec_->type == ParamType::kStringList ? ParamType::kPathList : ParamType::kPath;
    return *this;
  }
  // The input path may be absent when the pipeline is validated (an earlier run writes it): the
  // stage reports it at open() instead.
  ParamBuilder& may_not_exist() { spec_->may_not_exist = true; return *this; }
  // The field is an output path: resolved against the run's --output folder.
  ParamBuilder& output_path() { spec_->type = ParamType::kOutputPath; return *this; }
  // No default: the pipeline must set it.
  ParamBuilder& required() { spec_->required = true; spec_->default_value = std::monostate{}; return *this; }
  ParamBuilder& check(ValueCheck c) { spec_->checks.push_back(std::move(c)); return *this; }
  // The value names a frame of the pipeline's frame tree (frames.hpp): validate refuses one the
  // pipeline's `frames:` block does not declare, at the value's line, and two frame parameters of
  // one node that no chain of the tree joins. An empty value means "none" and is not checked.
  ParamBuilder& frame_name() {
    spec_->frame_name = true;
    spec_->checks.push_back({"a frame of the pipeline's frame tree", [](const ParamValue&) { return std::string(); }});
    return *this;
  }
  // A former name of the parameter: pipelines and --set may still write it, and `visionpipe
  // validate` warns (kind `deprecated`) at its line; writing both names is an error.
  ParamBuilder& deprecated_alias(std::string old_name) {
    spec_->deprecated_aliases.push_back(std::move(old_name));
    return *this;
  }
  // A runtime profile may change it between frames (a calibration file when the robot dives): the
  // stage must define reconfigure(const OpenContext&, const Params&) (stage.hpp), which the
  // executor calls with every value of the new profile before the first frame it applies to. A
  // kPath parameter's file is the stage's to reload there.
  ParamBuilder& reconfigurable() { spec_->reconfigurable = true; return *this; }

 private:
  ParamSpec* spec_;
};

// Binds the fields of a stage's parameter struct P to names (see the top of this file).
template <class P>
class ParamBinder {
 public:
  using Cross = std::function<void(const P&, std::vector<ParamIssue>&)>;

  template <class F>
  ParamBuilder field(std::string name, F P::*member, std::string doc) {
    static_assert(std::is_default_constructible_v<P>, "parameter structs need defaults");
    const P defaults{};
    auto setter = [member, name](P& p, const ParamValue& v) { p.*member = detail::from_value<F>(v, name); };
    return declare(std::move(name), detail::ParamTypeOf<F>::kType, detail::to_value(defaults.*member), std::move(doc),
                   std::move(setter));
  }

  // A parameter only validate-time checks read (advice to the validator, e.g. the working distance
  // a matcher's search range should cover): declared, typed, range-checked and shown by describe
  // like a field, but stored in no member of P. A warn_check reads it with param_as<F>(values, name).
  template <class F>
  ParamBuilder validate_only(std::string name, F default_value, std::string doc) {
    return declare(std::move(name), detail::ParamTypeOf<F>::kType, detail::to_value(default_value), std::move(doc),
                   [](P&, const ParamValue&) {});
  }

  // A check across several fields (e.g. "window larger than the image"), run at validate time.
  void cross_check(Cross c) { cross_.push_back(std::move(c)); }

  // A check whose findings are warnings, not errors: `visionpipe validate` lists them (severity
  // warning, with file, line, node and key) and the pipeline still validates and runs. It sees the
  // decoded struct and every value, validate_only parameters included.
  using WarnCheck = std::function<void(const P&, const ParamValues&, std::vector<ParamIssue>&)>;
  void warn_check(WarnCheck c) { warn_.push_back(std::move(c)); }

  const std::vector<ParamSpec>& specs() const { return specs_; }

  P decode(const ParamValues& values) const {
    P p{};
    for (size_t i = 0; i < specs_.size(); ++i) {
      if (values.has(specs_[i].name)) setters_[i](p, values.at(specs_[i].name));
    }
    return p;
  }

  // Errors of the cross checks, then warnings of the warn checks (severity set here, whatever the
  // check wrote).
  std::vector<ParamIssue> check_all(const ParamValues& values) const {
    std::vector<ParamIssue> issues;
    if (cross_.empty() && warn_.empty()) return issues;
    const P p = decode(values);
    for (const auto& c : cross_) c(p, issues);
    for (auto& issue : issues) issue.severity = IssueSeverity::kError;
    std::vector<ParamIssue> warnings;
    for (const auto& w : warn_) w(p, values, warnings);
    for (auto& issue : warnings) {
      issue.severity = IssueSeverity::kWarning;
      issues.push_back(std::move(issue));
    }
    return issues;
  }

 private:
  using Setter = std::function<void(P&, const ParamValue&)>;
  // One spec and its setter (a no-op for validate_only parameters).
  ParamBuilder declare(std::string name, ParamType type, ParamValue default_value, std::string doc, Setter setter) {
    ParamSpec spec;
    spec.name = std::move(name);
    spec.type = type;
    spec.default_value = std::move(default_value);
    spec.doc = std::move(doc);
    specs_.push_back(std::move(spec));
    setters_.push_back(std::move(setter));
    return ParamBuilder(specs_.back());
  }

  std::vector<ParamSpec> specs_;
  std::vector<Setter> setters_;
  std::vector<Cross> cross_;
  std::vector<WarnCheck> warn_;
};

// A value of `values` as a field of type F would hold it (for warn checks reading validate_only
// parameters). Throws when the name is not declared or the type does not fit.
template <class F>
F param_as(const ParamValues& values, const std::string& name) {
  return detail::from_value<F>(values.at(name), name);
}

// Reusable single-value checks.
namespace checks {

inline ValueCheck odd() {
  return {"odd", [](const ParamValue& v) -> std::string {
            auto* i = std::get_if<std::int64_t>(&v);
            if (i && *i % 2 == 0) return "must be odd, got " + std::to_string(*i);
            return {};
          }};
}

inline ValueCheck multiple_of(std::int64_t k) {
  return {"multiple of " + std::to_string(k), [k](const ParamValue& v) -> std::string {
            auto* i = std::get_if<std::int64_t>(&v);
            if (i && *i % k != 0)
              return "must be a multiple of " + std::to_string(k) + ", got " + std::to_string(*i);
            return {};
          }};
}

inline ValueCheck non_empty() {
  return {"non-empty", [](const ParamValue& v) -> std::string {
            if (auto* s = std::get_if<std::string>(&v); s && s->empty()) return "must not be empty";
            if (auto* l = std::get_if<std::vector<std::string>>(&v); l && l->empty()) return "must not be empty";
            if (auto* l = std::get_if<std::vector<double>>(&v); l && l->empty()) return "must not be empty";
            if (auto* l = std::get_if<std::vector<std::int64_t>>(&v); l && l->empty()) return "must not be empty";
            return {};
          }};
}

inline ValueCheck list_size(size_t n) {
  return {"exactly " + std::to_string(n) + " elements", [n](const ParamValue& v) -> std::string {
            size_t size = n;
            if (auto* l = std::get_if<std::vector<double>>(&v)) size = l->size();
            if (auto* l = std::get_if<std::vector<std::int64_t>>(&v)) size = l->size();
            if (auto* l = std::get_if<std::vector<std::string>>(&v)) size = l->size();
            if (size != n)
              return "must have exactly " + std::to_string(n) + " elements, got " + std::to_string(size);
            return {};
          }};
}

}  // namespace checks

}  // namespace visionpipe
