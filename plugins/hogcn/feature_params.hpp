// The feature parameters hogcn.train_svm and hogcn.detect_svm share (same names, same defaults, so
// a pipeline's variant changes both with one line), and the Colour Names table they name.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <visionpipe/params.hpp>

#include "color_names_table.hpp"
#include "features.hpp"

namespace visionpipe::hogcn {

// P has fields features, window_px, cell_px, color_names_table.
template <class P>
void declare_feature_params(ParamBinder<P>& b) {
  b.field("features", &P::features, "window features: hog (31 per cell), cn (11-bin Colour Names histogram per "
                                    "cell) or hog+cn (both, Eq. 1 of the HOG-CN paper)")
      .choices({"hog", "cn", "hog+cn"});
  b.field("window_px", &P::window_px, "side of the square detection window every sample is normalised to")
      .range(16, 512).unit("px");
  b.field("cell_px", &P::cell_px, "side of a HOG / Colour Names cell").range(2, 64).unit("px");
  b.field("color_names_table", &P::color_names_table,
          "Colour Names table file (w2c.txt / w2c.csv forms); empty = the project's derived table")
      .path();
  b.cross_check([](const P& p, std::vector<ParamIssue>& issues) {
    if (p.cell_px > 0 && p.window_px % p.cell_px != 0)
      issues.push_back({"window_px", "must be a multiple of cell_px (" + std::to_string(p.cell_px) + "), got " +
                                         std::to_string(p.window_px)});
  });
}

template <class P>
FeatureOptions feature_options_of(const P& p) {
  FeatureOptions o;
  o.features = parse_feature_set(p.features);
  o.window_px = p.window_px;
  o.cell_px = p.cell_px;
  return o;
}

// The table the parameters name, or null for features: hog. `owned` keeps a loaded table alive.
// Throws visionpipe::Error naming the parameter and the file.
inline const ColorNamesTable* table_for(const FeatureOptions& options, const std::string& file,
                                        std::unique_ptr<ColorNamesTable>& owned) {
  if (!uses_cn(options.features)) return nullptr;
  if (file.empty()) return &ColorNamesTable::derived();
  try {
    owned = std::make_unique<ColorNamesTable>(ColorNamesTable::load(file));
  } catch (const Error& e) {
    VP_THROW("parameter color_names_table: " << e.what());
  }
  return owned.get();
}

inline std::string table_source(const ColorNamesTable* table) { return table ? table->source() : std::string(); }

}  // namespace visionpipe::hogcn
