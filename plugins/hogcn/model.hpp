// The HOG-CN linear SVM model file: what hogcn.train_svm writes and hogcn.detect_svm reads.
//
// Format (JSON, one object; version 1):
//   format              "visionpipe.hogcn_svm"
//   version             1 (a file of another version is refused)
//   features            "hog" | "cn" | "hog+cn"
//   window_px, cell_px  the window side and the cell side, pixels
//   hog                 "dlib extract_fhog_features, 31 per cell" (informative)
//   descriptor_layout   "HOG of the cells row-major (31 each), then CN of the cells row-major (11 each)"
//   descriptor_length   cells^2 x (31 | 11 | 42)
//   color_names_table   the table's source(): "derived:<version>" or the file it was loaded from;
//                       "" for features: hog
//   label_name          class name given to detections
//   weights             descriptor_length numbers, in descriptor order
//   bias                the SVM offset: score = weights . descriptor + bias, positive = the object
//   training            summary (numbers): C, positives, negatives, hard_negatives, mining_rounds,
//                       training_accuracy_pct
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "features.hpp"

namespace visionpipe::hogcn {

inline constexpr const char* kModelFormat = "visionpipe.hogcn_svm";
inline constexpr int kModelVersion = 1;

struct LinearModel {
  FeatureOptions options;
  std::string color_names_source;
  std::string label_name = "object";
  std::vector<float> weights;
  double bias = 0.0;
  std::map<std::string, double> training;

  double score(const float* descriptor) const;

  // Writes atomically (temporary file + rename): a failure leaves no partial file.
  void save(const std::filesystem::path& file) const;
  // Throws visionpipe::Error naming the file and the key on a missing or wrong field, another
  // format or version, or weights of the wrong length.
  static LinearModel load(const std::filesystem::path& file);

  // Refuses (visionpipe::Error naming the file and the key) a model whose feature options or Colour
  // Names table differ from the ones a stage was configured with.
  void check_matches(const FeatureOptions& expected, const std::string& expected_table_source,
                     const std::filesystem::path& file) const;
};

}  // namespace visionpipe::hogcn
