#include "model.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include <visionpipe/error.hpp>
#include <visionpipe/io.hpp>

namespace visionpipe::hogcn {

using nlohmann::json;

double LinearModel::score(const float* descriptor) const {
  double s = bias;
  for (size_t i = 0; i < weights.size(); ++i) s += static_cast<double>(weights[i]) * descriptor[i];
  return s;
}

void LinearModel::save(const std::filesystem::path& file) const {
  json j;
  j["format"] = kModelFormat;
  j["version"] = kModelVersion;
  j["features"] = std::string(feature_set_name(options.features));
  j["window_px"] = options.window_px;
  j["cell_px"] = options.cell_px;
  j["hog"] = "dlib extract_fhog_features, 31 per cell";
  j["descriptor_layout"] = "HOG of the cells row-major (31 each), then CN of the cells row-major (11 each)";
  j["descriptor_length"] = options.descriptor_length();
  j["color_names_table"] = color_names_source;
  j["label_name"] = label_name;
  j["weights"] = weights;
  j["bias"] = bias;
  j["training"] = training;
  write_file_atomically(file, j.dump(1) + "\n");
}

namespace {

constexpr int kMaxModelWindowPx = 512;
constexpr int kMaxModelCellPx = 64;

const json& field(const json& j, const char* key, const std::filesystem::path& file) {
  auto it = j.find(key);
  if (it == j.end()) VP_THROW("model file '" << file.string() << "': missing key '" << key << "'");
  return *it;
}

template <class T>
T typed(const json& j, const char* key, const std::filesystem::path& file) {
  const json& v = field(j, key, file);
  try {
    return v.get<T>();
  } catch (const json::exception&) {
    VP_THROW("model file '" << file.string() << "': key '" << key << "' has the wrong type (" << v.type_name()
                            << ")");
  }
}

// An int key: a JSON integer in int's range. nlohmann's get<int>() converts any number, so
// "version": 1e300 would read as -2147483648.
int integer(const json& j, const char* key, const std::filesystem::path& file) {
  const json& v = field(j, key, file);
  constexpr std::int64_t kMin = std::numeric_limits<int>::min(), kMax = std::numeric_limits<int>::max();
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax)) return v.get<int>();
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() >= kMin && v.get<std::int64_t>() <= kMax)
    return v.get<int>();
  VP_THROW("model file '" << file.string() << "': key '" << key << "' must be an integer in ["
                          << std::numeric_limits<int>::min() << ", " << std::numeric_limits<int>::max() << "], got "
                          << v.dump());
}

}  // namespace

LinearModel LinearModel::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) VP_THROW("cannot open model file '" << file.string() << "'");
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    // Not only parse_error: a number too large for a double ("1e600", found by fuzzing) is out_of_range.
    VP_THROW("model file '" << file.string() << "' is not valid JSON: " << e.what());
  }
  if (!j.is_object()) VP_THROW("model file '" << file.string() << "': expected a JSON object");
  const auto format = typed<std::string>(j, "format", file);
  if (format != kModelFormat)
    VP_THROW("model file '" << file.string() << "': key 'format' is '" << format << "', expected '" << kModelFormat
                            << "'");
  const auto version = integer(j, "version", file);
  if (version != kModelVersion)
    VP_THROW("model file '" << file.string() << "': key 'version' is " << version << ", this build reads version "
                            << kModelVersion << " only");
  LinearModel m;
  try {
    m.options.features = parse_feature_set(typed<std::string>(j, "features", file));
  } catch (const Error& e) {
    VP_THROW("model file '" << file.string() << "': key 'features': " << e.what());
  }
  m.options.window_px = integer(j, "window_px", file);
  m.options.cell_px = integer(j, "cell_px", file);
  if (m.options.cell_px < 2 || m.options.window_px < m.options.cell_px || m.options.window_px % m.options.cell_px != 0)
    VP_THROW("model file '" << file.string() << "': keys 'window_px' (" << m.options.window_px << ") and 'cell_px' ("
                            << m.options.cell_px << "): the window must be a whole number of cells of at least 2 px");
  // The stages' parameter ranges (feature_params.hpp); a larger window would also overflow the
  // descriptor length.
  if (m.options.window_px > kMaxModelWindowPx || m.options.cell_px > kMaxModelCellPx)
    VP_THROW("model file '" << file.string() << "': keys 'window_px' (" << m.options.window_px << ") and 'cell_px' ("
                            << m.options.cell_px << "): at most " << kMaxModelWindowPx << " and " << kMaxModelCellPx
                            << " px");
  m.color_names_source = typed<std::string>(j, "color_names_table", file);
  m.label_name = typed<std::string>(j, "label_name", file);
  m.weights = typed<std::vector<float>>(j, "weights", file);
  m.bias = typed<double>(j, "bias", file);
  const auto length = integer(j, "descriptor_length", file);
  if (length != m.options.descriptor_length())
    VP_THROW("model file '" << file.string() << "': key 'descriptor_length' is " << length << ", but features "
                            << feature_set_name(m.options.features) << " on a " << m.options.window_px << " px window of "
                            << m.options.cell_px << " px cells give " << m.options.descriptor_length());
  if (m.weights.size() != static_cast<size_t>(length))
    VP_THROW("model file '" << file.string() << "': key 'weights' has " << m.weights.size() << " values, expected "
                            << length);
  for (size_t i = 0; i < m.weights.size(); ++i)
    if (!std::isfinite(m.weights[i]))
      VP_THROW("model file '" << file.string() << "': key 'weights' holds a non-finite value at index " << i
                              << " (a float's range is exceeded)");
  if (!std::isfinite(m.bias)) VP_THROW("model file '" << file.string() << "': key 'bias' is not finite");
  if (auto it = j.find("training"); it != j.end() && it->is_object())
    for (const auto& [key, value] : it->items())
      if (value.is_number()) m.training[key] = value.get<double>();
  return m;
}

void LinearModel::check_matches(const FeatureOptions& expected, const std::string& expected_table_source,
                                const std::filesystem::path& file) const {
  if (options.features != expected.features)
    VP_THROW("model file '" << file.string() << "': key 'features' is " << feature_set_name(options.features)
                            << " but the stage's parameter features is " << feature_set_name(expected.features));
  if (options.window_px != expected.window_px)
    VP_THROW("model file '" << file.string() << "': key 'window_px' is " << options.window_px
                            << " but the stage's parameter window_px is " << expected.window_px);
  if (options.cell_px != expected.cell_px)
    VP_THROW("model file '" << file.string() << "': key 'cell_px' is " << options.cell_px
                            << " but the stage's parameter cell_px is " << expected.cell_px);
  if (uses_cn(options.features) && color_names_source != expected_table_source)
    VP_THROW("model file '" << file.string() << "': key 'color_names_table' is '" << color_names_source
                            << "' but the stage uses the table '" << expected_table_source
                            << "' (set the parameter color_names_table to the model's table)");
}

}  // namespace visionpipe::hogcn
