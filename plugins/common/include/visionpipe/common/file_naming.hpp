// Output file names of the per-frame writers (io.disparity_writer, io.points_writer, eval.disparity's
// images): a stem pattern where "{index}" is the frame index and "{index:0N}" the same zero-padded
// to N digits, plus the format's extension.
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::common {

// Empty when `pattern` is usable, else what is wrong (for a validate-time check).
std::string stem_pattern_problem(const std::string& pattern);
// The stem for one frame. `pattern` must be usable.
std::string expand_stem(const std::string& pattern, std::uint64_t index);
// A ValueCheck wrapping stem_pattern_problem.
ValueCheck stem_pattern_check();

}  // namespace visionpipe::common
