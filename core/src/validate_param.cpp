// Decoding one YAML parameter value against its ParamSpec: type, range, choices, checks, paths.
//
// Scalars are read by YAML 1.2 core-schema rules, stricter than yaml-cpp's as<T>(): a bool is
// true/false (not yes/on), an int is an integer literal (3.5 and 1e3 are not ints), and a quoted
// scalar ("64") is text, never a number.
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <regex>
#include <sstream>
#include <system_error>

#include "visionpipe/core/validate.hpp"

namespace visionpipe::core {

namespace fs = std::filesystem;

namespace {

struct Failure {
  std::string kind;
  std::string message;
};

bool is_quoted(const YAML::Node& node) { return node.Tag() == "!"; }

// What a value is, as a user would recognise it in "expected int, got ...".
std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return is_quoted(node) ? "text \"" + node.Scalar() + "\"" : node.Scalar();
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Null: return "nothing (null)";
    default: return "nothing";
  }
}

std::optional<bool> parse_bool(const std::string& text) {
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  return std::nullopt;
}

enum class IntParse { kOk, kNotInt, kTooLarge };

IntParse parse_int(const std::string& text, std::int64_t& out) {
  static const std::regex kDecimal("[-+]?[0-9]+");
  static const std::regex kHex("0x[0-9a-fA-F]+");
  static const std::regex kOctal("0o[0-7]+");
  int base = 10;
  std::string digits = text;
  if (std::regex_match(text, kHex)) {
    base = 16;
    digits = text.substr(2);
  } else if (std::regex_match(text, kOctal)) {
    base = 8;
    digits = text.substr(2);
  } else if (!std::regex_match(text, kDecimal)) {
    return IntParse::kNotInt;
  }
  if (!digits.empty() && digits[0] == '+') digits.erase(0, 1);
  const auto result = std::from_chars(digits.data(), digits.data() + digits.size(), out, base);
  if (result.ec == std::errc::result_out_of_range) return IntParse::kTooLarge;
  return result.ec == std::errc() && result.ptr == digits.data() + digits.size() ? IntParse::kOk
                                                                                 : IntParse::kNotInt;
}

std::optional<double> parse_double(const std::string& text) {
  static const std::regex kFloat("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
  static const std::regex kInf("[-+]?\\.(inf|Inf|INF)");
  static const std::regex kNan("\\.(nan|NaN|NAN)");
  if (std::regex_match(text, kInf))
    return text[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  if (std::regex_match(text, kNan)) return std::numeric_limits<double>::quiet_NaN();
  if (std::int64_t i = 0; parse_int(text, i) == IntParse::kOk) return static_cast<double>(i);
  if (!std::regex_match(text, kFloat)) return std::nullopt;
  try {
    return std::stod(text);
  } catch (const std::out_of_range&) {
    return text[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
}

// "in [16, 1024]", ">= 0", "<= 1".
std::string range_text(const ParamSpec& spec) {
  const std::string range = format_range(spec);
  return spec.min && spec.max ? "in " + range : range;
}

// Written so that NaN is out of every range.
std::optional<Failure> check_range(const ParamSpec& spec, double value, const std::string& written,
                                   const std::string& element) {
  if (!spec.min && !spec.max) return std::nullopt;
  const bool ok = (!spec.min || value >= *spec.min) && (!spec.max || value <= *spec.max);
  if (ok) return std::nullopt;
  return Failure{kind::kOutOfRange, element + "must be " + range_text(spec) + ", got " + written};
}

enum class ElementType { kBool, kInt, kDouble, kText };

std::string element_type_name(ElementType type) {
  switch (type) {
    case ElementType::kBool: return "bool (true or false)";
    case ElementType::kInt: return "int";
    case ElementType::kDouble: return "double";
    case ElementType::kText: return "text";
  }
  return "?";
}

// One scalar as bool/int64/double/string. `element` prefixes messages ("element 2: ").
std::variant<Failure, bool, std::int64_t, double, std::string> decode_scalar(
    const ParamSpec& spec, ElementType type, const YAML::Node& node, const std::string& element) {
  const std::string expected = element + "expected " + element_type_name(type) + ", got " + describe(node);
  if (!node.IsScalar()) return Failure{kind::kWrongType, expected};
  const std::string& text = node.Scalar();
  if (type == ElementType::kText) return text;
  if (is_quoted(node)) return Failure{kind::kWrongType, expected};
  switch (type) {
    case ElementType::kBool: {
      if (auto b = parse_bool(text)) return *b;
      return Failure{kind::kWrongType, expected};
    }
    case ElementType::kInt: {
      std::int64_t value = 0;
      switch (parse_int(text, value)) {
        case IntParse::kNotInt: return Failure{kind::kWrongType, expected};
        case IntParse::kTooLarge:
          return Failure{kind::kOutOfRange, element + "value " + text + " does not fit in a 64-bit int"};
        case IntParse::kOk: break;
      }
      if (auto f = check_range(spec, static_cast<double>(value), text, element)) return *f;
      return value;
    }
    case ElementType::kDouble: {
      auto value = parse_double(text);
      if (!value) return Failure{kind::kWrongType, expected};
      if (auto f = check_range(spec, *value, text, element)) return *f;
      return *value;
    }
    case ElementType::kText: break;
  }
  return Failure{kind::kWrongType, expected};
}

fs::path absolute_of(const fs::path& p) {
  std::error_code ec;
  fs::path abs = fs::absolute(p, ec);
  return (ec ? p : abs).lexically_normal();
}

// Relative -> against `base`, then absolute and normal. Glob characters pass through untouched;
// an empty path stays empty (it means "not given").
std::string resolve_path(const std::string& written, const fs::path& base) {
  if (written.empty()) return written;
  const fs::path p(written);
  return absolute_of(p.is_absolute() ? p : base / p).string();
}

std::string choices_text(const std::vector<std::string>& choices) {
  std::string out;
  for (size_t i = 0; i < choices.size(); ++i) out += (i ? ", " : "") + choices[i];
  return out;
}

std::variant<Failure, ParamValue> decode(const ParamSpec& spec, const YAML::Node& value,
                                         const fs::path& base_dir, const fs::path& output_dir) {
  auto scalar = [&](ElementType type) -> std::variant<Failure, ParamValue> {
    auto decoded = decode_scalar(spec, type, value, "");
    if (auto* f = std::get_if<Failure>(&decoded)) return *f;
    return std::visit(
        [](auto&& v) -> ParamValue {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, Failure>) return std::monostate{};
          else return v;
        },
        decoded);
  };
  auto list = [&](ElementType type, auto element_tag) -> std::variant<Failure, ParamValue> {
    using Element = decltype(element_tag);
    if (!value.IsSequence())
      return Failure{kind::kWrongType, "expected a list of " + element_type_name(type) + ", got " + describe(value)};
    std::vector<Element> out;
    size_t index = 0;
    for (const auto& item : value) {
      ++index;
      auto decoded = decode_scalar(spec, type, item, "element " + std::to_string(index) + ": ");
      if (auto* f = std::get_if<Failure>(&decoded)) return *f;
      out.push_back(std::get<Element>(decoded));
    }
    return ParamValue(std::move(out));
  };

  switch (spec.type) {
    case ParamType::kBool: return scalar(ElementType::kBool);
    case ParamType::kInt: return scalar(ElementType::kInt);
    case ParamType::kDouble: return scalar(ElementType::kDouble);
    case ParamType::kString: return scalar(ElementType::kText);
    case ParamType::kEnum: {
      auto decoded = scalar(ElementType::kText);
      if (auto* f = std::get_if<Failure>(&decoded)) return *f;
      const auto& text = std::get<std::string>(std::get<ParamValue>(decoded));
      if (std::find(spec.choices.begin(), spec.choices.end(), text) != spec.choices.end()) return decoded;
      std::string message = "must be one of " + choices_text(spec.choices) + ", got '" + text + "'";
      if (auto near = nearest_name(text, spec.choices); !near.empty()) message += "; did you mean " + near + "?";
      return Failure{kind::kOutOfRange, message};
    }
    case ParamType::kPath:
    case ParamType::kOutputPath: {
      if (!value.IsScalar())
        return Failure{kind::kWrongType, std::string("expected a path, got ") + describe(value)};
      const auto& base = spec.type == ParamType::kPath ? base_dir : output_dir;
      return ParamValue(resolve_path(value.Scalar(), base));
    }
    case ParamType::kIntList: return list(ElementType::kInt, std::int64_t{});
    case ParamType::kDoubleList: return list(ElementType::kDouble, double{});
    case ParamType::kStringList: return list(ElementType::kText, std::string{});
    case ParamType::kPathList: {
      if (!value.IsSequence())
        return Failure{kind::kWrongType, "expected a list of paths, got " + describe(value)};
      std::vector<std::string> out;
      size_t index = 0;
      for (const auto& item : value) {
        ++index;
        if (!item.IsScalar())
          return Failure{kind::kWrongType,
                         "element " + std::to_string(index) + ": expected a path, got " + describe(item)};
        out.push_back(resolve_path(item.Scalar(), base_dir));
      }
      return ParamValue(std::move(out));
    }
  }
  return Failure{kind::kWrongType, "unsupported parameter type"};
}

}  // namespace

std::optional<ParamValue> decode_param(const ParamSpec& spec, const YAML::Node& value,
                                       const fs::path& base_dir, const fs::path& output_dir,
                                       std::string& error_kind, std::string& error_message) {
  auto decoded = decode(spec, value, base_dir, output_dir);
  if (auto* f = std::get_if<Failure>(&decoded)) {
    error_kind = f->kind;
    error_message = f->message;
    return std::nullopt;
  }
  ParamValue result = std::get<ParamValue>(std::move(decoded));
  for (const auto& check : spec.checks) {
    if (!check.test) continue;
    std::string problem = check.test(result);
    if (!problem.empty()) {
      error_kind = kind::kOutOfRange;
      error_message = std::move(problem);
      return std::nullopt;
    }
  }
  return result;
}

ParamValue resolve_default_path(const ParamSpec& spec, const fs::path& base_dir,
                                const fs::path& output_dir) {
  const ParamValue& value = spec.default_value;
  switch (spec.type) {
    case ParamType::kPath:
      if (auto* s = std::get_if<std::string>(&value)) return resolve_path(*s, base_dir);
      break;
    case ParamType::kOutputPath:
      if (auto* s = std::get_if<std::string>(&value)) return resolve_path(*s, output_dir);
      break;
    case ParamType::kPathList:
      if (auto* l = std::get_if<std::vector<std::string>>(&value)) {
        std::vector<std::string> out;
        for (const auto& p : *l) out.push_back(resolve_path(p, base_dir));
        return out;
      }
      break;
    default: break;
  }
  return value;
}

std::string format_range(const ParamSpec& spec) {
  // A stream rather than "literal" + std::string, which trips GCC 12's -Wrestrict false positive.
  std::ostringstream os;
  if (spec.min && spec.max) os << '[' << readable_number(*spec.min) << ", " << readable_number(*spec.max) << ']';
  else if (spec.min) os << ">= " << readable_number(*spec.min);
  else if (spec.max) os << "<= " << readable_number(*spec.max);
  return os.str();
}

std::string readable_number(double value) {
  std::ostringstream os;
  os << std::setprecision(15) << value;
  return os.str();
}

}  // namespace visionpipe::core
