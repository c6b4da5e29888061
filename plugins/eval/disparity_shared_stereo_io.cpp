// io.disparity_writer's colour mapping and file naming, compiled into the eval plugin as well: the
// ground-truth image of eval.disparity must use exactly the writer's mapping (same colour map, same
// range) so that the two PNGs compare pixel for pixel, and its file names follow the same
// {index}/{index:06} rule. One implementation, built into both plugins (each keeps its own hidden
// copy of the symbols; the writer stage itself is not registered here).
#include "stereo_io/file_naming.cpp"        // NOLINT(bugprone-suspicious-include)
#include "stereo_io/disparity_writer.cpp"   // NOLINT(bugprone-suspicious-include)
