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
  const size_t listed = std::min(ds.size(), kMaxListedDiagnostics);
  for (size_t i = 0; i < listed; ++i) out += format_diagnostic(ds[i]) + "\n";
  if (listed == ds.size()) return out;
  const auto errors = static_cast<size_t>(std::count_if(ds.begin() + static_cast<std::ptrdiff_t>(listed), ds.end(),
                                                        [](const Diagnostic& d) { return d.severity == Severity::kError; }));
  const size_t warnings = ds.size() - listed - errors;
  out += "... and ";
  if (errors > 0) out += std::to_string(errors) + " more " + (errors == 1 ? "error" : "errors");
  if (errors > 0 && warnings > 0) out += " and ";
  if (warnings > 0) out += std::to_string(warnings) + " more " + (warnings == 1 ? "warning" : "warnings");
  out += " (the first " + std::to_string(listed) + " are listed)\n";
  return out;
}

nlohmann::json diagnostics_to_json(const std::vector<Diagnostic>& ds) {
  nlohmann::json list = nlohmann::json::array();
  const size_t listed = std::min(ds.size(), kMaxListedDiagnostics);
  for (size_t i = 0; i < listed; ++i) {
    const Diagnostic& d = ds[i];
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
// from "num_disparities". Three rolling rows; stops as soon as every entry of a row exceeds
// `limit` (the answer is then "more than limit").
size_t edit_distance(const std::string& a, const std::string& b, size_t limit) {
  const size_t n = a.size(), m = b.size();
  std::vector<size_t> before(m + 1), previous(m + 1), current(m + 1);
  for (size_t j = 0; j <= m; ++j) previous[j] = j;
  for (size_t i = 1; i <= n; ++i) {
    current[0] = i;
    size_t row_min = current[0];
    for (size_t j = 1; j <= m; ++j) {
      const size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], before[j - 2] + 1);
      row_min = std::min(row_min, current[j]);
    }
    if (row_min > limit) return limit + 1;
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[m];
}
}  // namespace

std::string with_suggestion(std::string message, const std::string& suggestion) {
  if (!suggestion.empty()) message += "; did you mean " + suggestion + "?";
  return message;
}

std::string nearest_name(const std::string& name, const std::vector<std::string>& candidates) {
  if (name.size() > kMaxSuggestedName) return {};
  // Plausible: at most a third of the name's letters wrong (and at least one allowed).
  const size_t allowed = std::max<size_t>(1, name.size() / 3);
  std::string best;
  size_t best_distance = allowed + 1;
  for (const auto& c : candidates) {
    // The distance is at least the difference in length: most candidates need no table.
    const size_t length_gap = c.size() > name.size() ? c.size() - name.size() : name.size() - c.size();
    if (length_gap >= best_distance) continue;
    const size_t dist = edit_distance(name, c, best_distance - 1);
    if (dist < best_distance) {
      best_distance = dist;
      best = c;
    }
  }
  return best;
}

}  // namespace visionpipe::core
