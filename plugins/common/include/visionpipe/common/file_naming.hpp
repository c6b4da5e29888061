// Output file names of the per-frame writers, one parser for all of them: "{index}" is the frame
// index, "{index:0N}" the same zero-padded to N digits (1..20), and where the writer allows it
// "{camera}" the image's camera. io.image_writer and io.labelled_image_writer write whole file
// names (and check the extension); io.disparity_writer, io.points_writer and eval.disparity's
// images write stems to which the format's extension is added.
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::common {

// Which placeholders a pattern may use.
enum class NameFields { kIndex, kIndexAndCamera };

// Empty when `pattern` is usable (not empty, no '/', well-formed placeholders, {index} present),
// else what is wrong (for a validate-time check).
std::string file_name_pattern_problem(const std::string& pattern, NameFields fields);
// The name for one frame. Throws on a malformed pattern.
std::string expand_file_name(const std::string& pattern, std::uint64_t index, const std::string& camera = {});

// Empty when `pattern` is usable, else what is wrong (for a validate-time check).
std::string stem_pattern_problem(const std::string& pattern);
// The stem for one frame. `pattern` must be usable.
std::string expand_stem(const std::string& pattern, std::uint64_t index);
// A ValueCheck wrapping stem_pattern_problem.
ValueCheck stem_pattern_check();

}  // namespace visionpipe::common
