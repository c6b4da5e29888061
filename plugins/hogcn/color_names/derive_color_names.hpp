// Derivation of the project's own Colour Names table from the X11 colour names (/usr/share/X11/rgb.txt
// of Debian's x11-common): label the X11 colours whose names contain exactly one basic colour term,
// then give every RGB bin a probability vector by Gaussian-kernel class densities in CIELAB. The
// method and its figures are documented in share/colornames/README.md; the shipped table is
// share/colornames/derived_w2c.csv, written by the program visionpipe_derive_color_names.
#pragma once

#include "color_names_table.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace visionpipe::hogcn {

// One line of rgb.txt.
struct X11Colour {
  std::string name;  // as written, e.g. "dark slate gray"
  int r = 0, g = 0, b = 0;
  int line = 0;
};

// Reads rgb.txt ("R G B name", '!' comments); throws visionpipe::Error naming file:line.
std::vector<X11Colour> read_x11_colours(const std::filesystem::path& file);

// Lower case, blanks removed, "grey" spelt "gray": "Dark Slate Grey" -> "darkslategray".
std::string normalized_colour_name(std::string_view name);

// The basic colour term of a normalized name: the index in color_name_labels() when the name
// contains exactly one term (after the synonym list of the README), -1 when none, -2 when several.
int basic_term_of(std::string_view normalized_name);

// The name without its shade number: "red3" -> "red".
std::string base_colour_name(std::string_view normalized_name);

// Black, grey, white and brown name a lightness as much as a hue (brown is a dark orange/yellow):
// scaling a colour's value can change them.
bool is_lightness_name(int label);

// Labelled X11 samples: one per distinct normalized name, labelled by basic_term_of() of its base
// name. Shade variants ("red1".."red4", value scaled to 100/93/80/55 %) are kept for the 7 hue names
// and left out for the lightness names (which also drops the grey ramp gray0..gray100).
struct LabelledSample {
  std::string name;   // normalized
  std::string group;  // base_colour_name(name): the variants of one name, held out together
  int label = 0;     // index in color_name_labels()
  int r = 0, g = 0, b = 0;
  double lab[3] = {0, 0, 0};
};
std::vector<LabelledSample> label_x11_colours(const std::vector<X11Colour>& colours);

// sRGB (D65, 8-bit scale, fractional values allowed) to CIELAB (D65 white).
void srgb_to_lab(double r, double g, double b, double lab[3]);

// Kernel bandwidths tried by the leave-one-out selection (CIELAB Delta E units).
const std::vector<double>& candidate_bandwidths();

struct BandwidthScore {
  double sigma = 0;
  int correct = 0;               // samples whose held-out top name is their label
  int samples = 0;
  double mean_log_probability = 0;  // of the true label, held out
};

// Leave-one-out over the samples for each candidate bandwidth: each sample is predicted from the
// others minus its group (its sibling shades would make it trivial) and minus every sample of the
// same RGB ("navy" and "navyblue").
std::vector<BandwidthScore> leave_one_out_scores(const std::vector<LabelledSample>& samples);
// The best: most correct, then highest mean log probability, then the smaller sigma.
double select_bandwidth(const std::vector<BandwidthScore>& scores);

// p(name | colour) for a CIELAB colour: each sample an isotropic Gaussian kernel of width sigma,
// p(name) proportional to the sum of the kernels of its samples (a class with more X11 names gets
// a larger prior). `held_out`, for leave-one-out, leaves out its group and every sample of its RGB.
void name_probabilities(const std::vector<LabelledSample>& samples, double sigma, const double lab[3],
                        double out[kColorNameCount], const LabelledSample* held_out = nullptr);

struct Derivation {
  std::vector<X11Colour> colours;
  std::vector<LabelledSample> samples;
  std::vector<BandwidthScore> bandwidth_scores;
  double sigma = 0;
  std::string csv;  // the table in the published CSV form
};

// The whole derivation, deterministic: same rgb.txt -> byte-identical csv.
Derivation derive_color_names(const std::filesystem::path& rgb_txt);

}  // namespace visionpipe::hogcn
