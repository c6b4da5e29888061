#include "visionpipe/core/diagnostic.hpp"

#include <algorithm>
#include <sstream>

#include <nlohmann/json.hpp>

namespace visionpipe::core {

std::string SourceLoc::str() const {
  std::ostringstream os;
  os << (file.empty() ? "<unknown>" : file);
  if (line > 0) {
    os << ':' << line;
    if (column > 0) os << ':' << column;
  }
  return os.str();
}

std::string format_diagnostic(const Diagnostic& d) {
  std::ostringstream os;
  os << d.loc.str() << ": " << (d.severity == Severity::kError ? "error" : "warning") << ": ";
  if (!d.node_id.empty()) os << "node '" << d.node_id << "'" << (d.key.empty() ? ": " : ", ");
  if (!d.key.empty()) os << "key '" << d.key << "': ";
  os << d.message << " [" << d.kind << "]";
  return os.str();
}

std::string format_diagnostics(const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += format_diagnostic(d) + "\n";
  return out;
}

nlohmann::json diagnostics_to_json(const std::vector<Diagnostic>& ds) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& d : ds) {
    list.push_back({{"severity", d.severity == Severity::kError ? "error" : "warning"},
                    {"kind", d.kind},
                    {"file", d.loc.file},
                    {"line", d.loc.line},
                    {"column", d.loc.column},
                    {"node", d.node_id},
                    {"key", d.key},
                    {"message", d.message}});
  }
  return list;
}

bool has_errors(const std::vector<Diagnostic>& ds) {
  return std::any_of(ds.begin(), ds.end(), [](const Diagnostic& d) { return d.severity == Severity::kError; });
}

namespace {
// Optimal string alignment distance (Levenshtein with transpositions): "num_disparites" is one edit
// from "num_disparities".
size_t edit_distance(const std::string& a, const std::string& b) {
  const size_t n = a.size(), m = b.size();
  std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
  for (size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (size_t i = 1; i <= n; ++i) {
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}
}  // namespace

std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::string::npos;
  for (const auto& c : candidates) {
    const size_t dist = edit_distance(name, c);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  // Plausible: at most a third of the name's letters wrong (and at least one allowed).
  const size_t allowed = std::max<size_t>(1, name.size() / 3);
  return best_distance <= allowed ? best : std::string();
}

}  // namespace visionpipe::core
