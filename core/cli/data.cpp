// `visionpipe data list|verify`: the catalogue of public data sets the pipelines read
// (share/datasets.yaml) and a check of a downloaded copy against it: each set's layout (files or
// globs that must be there) and, where the catalogue lists checksums, every listed file's SHA-256.
// Nothing is downloaded.
#include <fnmatch.h>

#include <openssl/evp.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "cli.hpp"

namespace visionpipe::cli {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Dataset {
  std::string name, title, folder, source, cite, layout_description;
  std::vector<std::string> required;  // files or globs, relative to the set's folder
  std::optional<fs::path> checksums;  // a sha256sum list, absolute
  std::string checksums_written;      // as the catalogue spells it
};

// Reports "FILE:LINE:COLUMN: key: message" for a catalogue mistake.
struct CatalogueError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void catalogue_error(const fs::path& file, const YAML::Mark& mark, const std::string& key,
                                  const std::string& message) {
  std::ostringstream out;
  out << file.string();
  if (!mark.is_null()) out << ":" << mark.line + 1 << ":" << mark.column + 1;
  out << ": key '" << key << "': " << message;
  throw CatalogueError(out.str());
}

std::string text_field(const fs::path& file, const YAML::Node& entry, const std::string& key, bool required) {
  const YAML::Node value = entry[key];
  if (!value || value.IsNull()) {
    if (required) catalogue_error(file, entry.Mark(), key, "missing (every data set names it)");
    return {};
  }
  if (!value.IsScalar()) catalogue_error(file, value.Mark(), key, "must be a text");
  return value.Scalar();
}

std::vector<Dataset> read_catalogue(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw CatalogueError(file.string() + ": cannot read the data set catalogue");
  } catch (const YAML::Exception& e) {
    catalogue_error(file, e.mark, "", "invalid YAML: " + e.msg);
  }
  const YAML::Node list = root.IsMap() ? root["datasets"] : YAML::Node();
  if (!list || !list.IsSequence())
    catalogue_error(file, root.Mark(), "datasets", "the catalogue is a mapping with a 'datasets' list");
  std::vector<Dataset> sets;
  for (const YAML::Node& entry : list) {
    if (!entry.IsMap()) catalogue_error(file, entry.Mark(), "datasets", "each data set is a mapping");
    Dataset d;
    d.name = text_field(file, entry, "name", true);
    d.title = text_field(file, entry, "title", true);
    d.folder = text_field(file, entry, "folder", true);
    d.source = text_field(file, entry, "source", true);
    d.cite = text_field(file, entry, "cite", false);
    if (fs::path(d.folder).is_absolute() || d.folder.find("..") != std::string::npos)
      catalogue_error(file, entry["folder"].Mark(), "folder", "must be a relative folder inside the data folder");
    for (const Dataset& other : sets)
      if (other.name == d.name) catalogue_error(file, entry["name"].Mark(), "name", "'" + d.name + "' is listed twice");
    const YAML::Node layout = entry["layout"];
    if (!layout || !layout.IsMap()) catalogue_error(file, entry.Mark(), "layout", "missing: a mapping (description, required)");
    d.layout_description = text_field(file, layout, "description", true);
    const YAML::Node required = layout["required"];
    if (!required || !required.IsSequence() || required.size() == 0)
      catalogue_error(file, layout.Mark(), "required", "a non-empty list of files or globs the set must hold");
    for (const YAML::Node& r : required) {
      if (!r.IsScalar() || r.Scalar().empty()) catalogue_error(file, r.Mark(), "required", "each entry is a file or glob");
      d.required.push_back(r.Scalar());
    }
    const YAML::Node checksums = entry["checksums"];
    if (!checksums) catalogue_error(file, entry.Mark(), "checksums", "missing: a sha256sum list file, or null for none");
    if (!checksums.IsNull()) {
      if (!checksums.IsScalar()) catalogue_error(file, checksums.Mark(), "checksums", "must be a file name or null");
      d.checksums_written = checksums.Scalar();
      d.checksums = (file.parent_path() / d.checksums_written).lexically_normal();
      std::error_code ec;
      if (!fs::is_regular_file(*d.checksums, ec))
        catalogue_error(file, checksums.Mark(), "checksums", "'" + d.checksums->string() + "' does not exist");
    }
    sets.push_back(std::move(d));
  }
  return sets;
}

// The catalogue: --catalogue, else the installed one (relative to this program, so a relocated
// install finds its own), else the source tree's this program was built from.
fs::path find_catalogue(const GlobalOptions& global, const std::optional<fs::path>& given) {
  if (given) return *given;
  std::error_code ec;
  const fs::path installed = global.executable.parent_path() / ".." / "share" / "visionpipe" / "share" / "datasets.yaml";
  if (fs::is_regular_file(installed, ec)) return installed.lexically_normal();
  return fs::path(VISIONPIPE_SOURCE_SHARE_DIR) / "datasets.yaml";
}

struct ChecksumEntry {
  std::string sha256, path;
  int line = 0;
};

std::vector<ChecksumEntry> read_checksums(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw CatalogueError(file.string() + ": cannot read the checksum list");
  std::vector<ChecksumEntry> entries;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    // sha256sum's format: 64 hex digits, a space, then ' ' (text) or '*' (binary), then the path.
    const bool hex = line.size() > 66 && std::all_of(line.begin(), line.begin() + 64, [](char c) {
                       return std::isxdigit(static_cast<unsigned char>(c)) != 0;
                     });
    if (!hex || line[64] != ' ' || (line[65] != ' ' && line[65] != '*'))
      throw CatalogueError(file.string() + ":" + std::to_string(number) +
                           ": not a sha256sum line ('<64 hex digits>  <path>')");
    std::string sha = line.substr(0, 64);
    std::transform(sha.begin(), sha.end(), sha.begin(), [](char c) { return static_cast<char>(std::tolower(c)); });
    entries.push_back({sha, line.substr(66), number});
  }
  return entries;
}

// SHA-256 of a file, lower-case hex; empty when it cannot be read.
std::string sha256_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return {};
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1) return {};
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    if (in.gcount() > 0 && EVP_DigestUpdate(context.get(), buffer.data(), static_cast<size_t>(in.gcount())) != 1)
      return {};
  }
  if (in.bad()) return {};
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_DigestFinal_ex(context.get(), digest.data(), &length) != 1) return {};
  static const char* kHex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < length; ++i) {
    out += kHex[digest[i] >> 4];
    out += kHex[digest[i] & 15];
  }
  return out;
}

// Every regular file under `root`, relative, '/'-separated, sorted.
std::vector<std::string> files_under(const fs::path& root) {
  std::vector<std::string> files;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) files.push_back(it->path().lexically_relative(root).generic_string());
  std::sort(files.begin(), files.end());
  return files;
}

struct SetReport {
  const Dataset* set = nullptr;
  bool present = false;
  size_t files = 0, layout_checked = 0, checksums_matched = 0, extra = 0;
  bool checksums_listed = false;
  std::vector<std::string> problems;  // each names the file (and the list's line)
  bool ok() const { return present && problems.empty(); }
};

SetReport verify_set(const Dataset& set, const fs::path& data_dir) {
  SetReport report;
  report.set = &set;
  const fs::path root = data_dir / set.folder;
  std::error_code ec;
  report.present = fs::is_directory(root, ec);
  if (!report.present) {
    report.problems.push_back(root.string() + ": not found (the set's folder, '" + set.folder + "')");
    return report;
  }
  const std::vector<std::string> files = files_under(root);
  report.files = files.size();
  for (const std::string& pattern : set.required) {
    const bool found = std::any_of(files.begin(), files.end(), [&pattern](const std::string& f) {
      return ::fnmatch(pattern.c_str(), f.c_str(), FNM_PATHNAME) == 0;
    });
    ++report.layout_checked;
    if (!found) report.problems.push_back((root / pattern).string() + ": missing (the layout requires it)");
  }
  if (!set.checksums) return report;
  report.checksums_listed = true;
  const std::vector<ChecksumEntry> entries = read_checksums(*set.checksums);
  std::vector<std::string> listed;
  for (const ChecksumEntry& e : entries) {
    listed.push_back(e.path);
    const fs::path file = root / e.path;
    const std::string where = " (" + set.checksums_written + ":" + std::to_string(e.line) + ")";
    if (!fs::is_regular_file(file, ec)) {
      report.problems.push_back(file.string() + ": missing" + where);
      continue;
    }
    const std::string actual = sha256_of(file);
    if (actual.empty())
      report.problems.push_back(file.string() + ": cannot be read" + where);
    else if (actual != e.sha256)
      report.problems.push_back(file.string() + ": SHA-256 " + actual + ", the list says " + e.sha256 + where);
    else
      ++report.checksums_matched;
  }
  std::sort(listed.begin(), listed.end());
  for (const std::string& f : files)
    if (!std::binary_search(listed.begin(), listed.end(), f)) ++report.extra;
  return report;
}

// The data folder: DIR when given, else ${data} as the pipelines see it.
std::optional<fs::path> data_folder(const GlobalOptions& global, const std::optional<fs::path>& given,
                                    std::string& origin) {
  if (given) {
    origin = "given";
    return *given;
  }
  std::string problem;
  const auto value = core::variable_value("data", global.variables, problem);
  if (!value) {
    std::cerr << "visionpipe: error: " << problem << "\n";
    return std::nullopt;
  }
  origin = value->origin;
  return fs::path(value->value);
}

}  // namespace

int cmd_data(const GlobalOptions& global, const DataCommand& cmd) {
  std::vector<Dataset> catalogue;
  const fs::path catalogue_file = find_catalogue(global, cmd.catalogue);
  try {
    catalogue = read_catalogue(catalogue_file);
  } catch (const CatalogueError& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  std::string origin;
  const std::optional<fs::path> dir = data_folder(global, cmd.folder, origin);
  if (!dir) return kExitFailure;

  std::vector<const Dataset*> chosen;
  for (const std::string& name : cmd.datasets) {
    const auto it = std::find_if(catalogue.begin(), catalogue.end(), [&name](const Dataset& d) { return d.name == name; });
    if (it == catalogue.end()) {
      std::vector<std::string> names;
      for (const Dataset& d : catalogue) names.push_back(d.name);
      std::cerr << "visionpipe: error: "
                << core::with_suggestion("no data set '" + name + "' in " + catalogue_file.string(),
                                         core::nearest_name(name, names))
                << "\n";
      return kExitUsage;
    }
    chosen.push_back(&*it);
  }
  const bool named = !chosen.empty();
  if (!named)
    for (const Dataset& d : catalogue) chosen.push_back(&d);

  if (!cmd.verify) {  // list
    if (cmd.format == Format::kJson) {
      json out = {{"catalogue", catalogue_file.string()}, {"data_folder", dir->string()}, {"datasets", json::array()}};
      for (const Dataset* d : chosen) {
        std::error_code ec;
        out["datasets"].push_back({{"name", d->name},
                                   {"title", d->title},
                                   {"folder", d->folder},
                                   {"source", d->source},
                                   {"cite", d->cite},
                                   {"layout", d->layout_description},
                                   {"required", d->required},
                                   {"checksums", d->checksums ? json(d->checksums_written) : json(nullptr)},
                                   {"present", fs::is_directory(*dir / d->folder, ec)}});
      }
      std::cout << out.dump(2) << "\n";
      return kExitOk;
    }
    std::cout << "data folder: " << dir->string() << " (" << origin << ")\ncatalogue: " << catalogue_file.string()
              << "\n\n";
    for (const Dataset* d : chosen) {
      std::error_code ec;
      const bool present = fs::is_directory(*dir / d->folder, ec);
      std::cout << d->name << (present ? "  [present]" : "  [not here]") << "\n  " << d->title << "\n  folder: "
                << d->folder << "\n  source: " << d->source << "\n  checksums: "
                << (d->checksums ? d->checksums_written : std::string("none listed")) << "\n";
    }
    return kExitOk;
  }

  std::vector<SetReport> reports;
  try {
    for (const Dataset* d : chosen) {
      SetReport r = verify_set(*d, *dir);
      if (r.present || named) reports.push_back(std::move(r));
    }
  } catch (const CatalogueError& e) {
    std::cerr << "visionpipe: error: " << e.what() << "\n";
    return kExitFailure;
  }
  const bool all_ok = !reports.empty() && std::all_of(reports.begin(), reports.end(), [](const SetReport& r) { return r.ok(); });
  if (cmd.format == Format::kJson) {
    json out = {{"data_folder", dir->string()}, {"ok", all_ok}, {"datasets", json::array()}};
    for (const SetReport& r : reports)
      out["datasets"].push_back({{"name", r.set->name},
                                 {"present", r.present},
                                 {"ok", r.ok()},
                                 {"files", r.files},
                                 {"layout_checked", r.layout_checked},
                                 {"checksums_listed", r.checksums_listed},
                                 {"checksums_matched", r.checksums_matched},
                                 {"extra_files", r.extra},
                                 {"problems", r.problems}});
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "data folder: " << dir->string() << " (" << origin << ")\n";
    if (reports.empty()) std::cout << "no data set of " << catalogue_file.string() << " is in this folder\n";
    for (const SetReport& r : reports) {
      for (const std::string& p : r.problems) std::cout << "  " << p << "\n";
      std::cout << r.set->name << ": " << (r.ok() ? "ok" : "FAILED") << ", " << r.files << " files, layout "
                << r.layout_checked << " checked, ";
      if (r.checksums_listed)
        std::cout << r.checksums_matched << " checksums match";
      else
        std::cout << "no checksum list in the catalogue (contents not checked)";
      if (r.extra > 0) std::cout << ", " << r.extra << " files not in the list";
      std::cout << "\n";
    }
  }
  return all_ok ? kExitOk : kExitFailure;
}

}  // namespace visionpipe::cli
