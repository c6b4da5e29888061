// visionpipe_derive_color_names <rgb.txt> <out.csv>: writes the project's Colour Names table
// (share/colornames/derived_w2c.csv is this program's output for Debian's /usr/share/X11/rgb.txt)
// and prints the labelled samples and the bandwidth selection.
#include "derive_color_names.hpp"

#include <visionpipe/error.hpp>
#include <visionpipe/io.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace visionpipe::hogcn;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <rgb.txt> <out.csv>\n", argv[0]);
    return 2;
  }
  try {
    const Derivation d = derive_color_names(argv[1]);
    int per_label[kColorNameCount] = {};
    for (const LabelledSample& s : d.samples) ++per_label[s.label];
    std::printf("%zu X11 colours, %zu labelled samples:", d.colours.size(), d.samples.size());
    for (int c = 0; c < kColorNameCount; ++c) std::printf(" %s %d", color_name_labels()[c].data(), per_label[c]);
    std::printf("\nleave-one-out over the samples (sigma: correct/samples, mean log p):\n");
    for (const BandwidthScore& s : d.bandwidth_scores) {
      std::printf("  %5.1f: %d/%d, %.4f\n", s.sigma, s.correct, s.samples, s.mean_log_probability);
    }
    std::printf("selected sigma %.1f\n", d.sigma);
    visionpipe::write_file_atomically(argv[2], d.csv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
