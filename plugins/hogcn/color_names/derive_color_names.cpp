// Derivation of the Colour Names table from the X11 colour names; see derive_color_names.hpp and
// share/colornames/README.md.
#include "derive_color_names.hpp"

#include <visionpipe/error.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

namespace visionpipe::hogcn {

namespace {

// A term (or synonym) found as a substring of the normalized name, and the name it stands for.
struct TermRule {
  std::string_view text;
  std::string_view label;
};

// The 11 terms ("grey" is matched as "gray": names are normalized to that spelling), then the
// synonym list: words that name a single basic colour in ordinary dictionaries (navy = dark blue,
// violet/magenta/orchid/plum = purples, tan/chocolate/sienna = browns, gold(enrod) = yellow,
// olive = green, firebrick = red, snow/ivory = white). Ambiguous words (cyan, turquoise, coral,
// salmon, khaki, maroon, lavender, ...) are not listed: such names stay unlabelled.
constexpr TermRule kTermRules[] = {
    {"black", "black"},   {"blue", "blue"},     {"brown", "brown"},   {"gray", "grey"},
    {"green", "green"},   {"orange", "orange"}, {"pink", "pink"},     {"purple", "purple"},
    {"red", "red"},       {"white", "white"},   {"yellow", "yellow"}, {"navy", "blue"},
    {"violet", "purple"}, {"magenta", "purple"}, {"orchid", "purple"}, {"plum", "purple"},
    {"tan", "brown"},     {"chocolate", "brown"}, {"sienna", "brown"}, {"gold", "yellow"},
    {"olive", "green"},   {"firebrick", "red"}, {"snow", "white"},    {"ivory", "white"},
};

double srgb_to_linear(double v8) {
  const double v = v8 / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double lab_f(double t) {
  constexpr double kDelta = 6.0 / 29.0;
  return t > kDelta * kDelta * kDelta ? std::cbrt(t) : t / (3 * kDelta * kDelta) + 4.0 / 29.0;
}

double squared_distance(const double a[3], const double b[3]) {
  const double d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return d0 * d0 + d1 * d1 + d2 * d2;
}

// Fixed-point text so the file is byte-reproducible and compact; 4 decimals keep row sums within
// 11 * 5e-5 of 1 (kRowSumTolerance accepts 1e-3).
void append_row(std::string& csv, const double p[kColorNameCount]) {
  char buffer[16];
  for (int name = 0; name < kColorNameCount; ++name) {
    std::snprintf(buffer, sizeof buffer, "%.4f", p[name]);
    if (name > 0) csv += ',';
    csv += buffer;
  }
  csv += '\n';
}

}  // namespace

bool is_lightness_name(int label) {
  return label == color_name_index("black") || label == color_name_index("grey") ||
         label == color_name_index("white") || label == color_name_index("brown");
}

std::vector<X11Colour> read_x11_colours(const std::filesystem::path& file) {
  std::ifstream in(file);
  VP_CHECK(in, "X11 colour names '" << file.string() << "': cannot open for reading");
  std::vector<X11Colour> colours;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '!' || line[first] == '#') continue;
    std::istringstream fields(line);
    X11Colour colour;
    colour.line = line_number;
    VP_CHECK(fields >> colour.r >> colour.g >> colour.b,
             file.string() << ':' << line_number << ": expected \"R G B name\"");
    VP_CHECK(colour.r >= 0 && colour.r <= 255 && colour.g >= 0 && colour.g <= 255 && colour.b >= 0 &&
                 colour.b <= 255,
             file.string() << ':' << line_number << ": R, G, B must be 0..255");
    std::string word;
    while (fields >> word) colour.name += (colour.name.empty() ? "" : " ") + word;
    VP_CHECK(!colour.name.empty(), file.string() << ':' << line_number << ": the colour has no name");
    colours.push_back(std::move(colour));
  }
  VP_CHECK(!in.bad(), "X11 colour names '" << file.string() << "': read error");
  VP_CHECK(!colours.empty(), "X11 colour names '" << file.string() << "': no colours");
  return colours;
}

std::string normalized_colour_name(std::string_view name) {
  std::string out;
  for (const char c : name) {
    if (std::isspace(static_cast<unsigned char>(c))) continue;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  for (std::size_t at = out.find("grey"); at != std::string::npos; at = out.find("grey", at)) out[at + 2] = 'a';
  return out;
}

std::string base_colour_name(std::string_view normalized_name) {
  std::size_t end = normalized_name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(normalized_name[end - 1]))) --end;
  return std::string(normalized_name.substr(0, end));
}

int basic_term_of(std::string_view normalized_name) {
  std::set<int> labels;
  for (const TermRule& rule : kTermRules) {
    if (normalized_name.find(rule.text) != std::string_view::npos) labels.insert(color_name_index(rule.label));
  }
  if (labels.empty()) return -1;
  return labels.size() == 1 ? *labels.begin() : -2;
}

std::vector<LabelledSample> label_x11_colours(const std::vector<X11Colour>& colours) {
  std::vector<LabelledSample> samples;
  std::set<std::string> seen;
  for (const X11Colour& colour : colours) {
    const std::string name = normalized_colour_name(colour.name);
    if (name.empty() || !seen.insert(name).second) continue;  // "DarkRed" after "dark red"
    const std::string base = base_colour_name(name);
    const bool shade_variant = base.size() < name.size();
    const int label = basic_term_of(base);
    if (label < 0) continue;
    // Shade variants 1..4 scale the HSV value to 100, 93, 80 and 55 %. A hue name survives that
    // ("red4" is a dark red); a lightness name does not: "antiquewhite4" (139,131,120) is no white,
    // "chocolate1" (255,127,36) no brown, "gray0".."gray100" run from black to white.
    if (shade_variant && is_lightness_name(label)) continue;
    LabelledSample sample;
    sample.name = name;
    sample.group = base;
    sample.label = label;
    sample.r = colour.r;
    sample.g = colour.g;
    sample.b = colour.b;
    srgb_to_lab(colour.r, colour.g, colour.b, sample.lab);
    samples.push_back(std::move(sample));
  }
  return samples;
}

void srgb_to_lab(double r, double g, double b, double lab[3]) {
  const double rl = srgb_to_linear(r), gl = srgb_to_linear(g), bl = srgb_to_linear(b);
  // IEC 61966-2-1 sRGB -> XYZ, divided by the matrix's own white (its row sums, the D65 white to
  // the matrix's 4 digits) so that RGB white is exactly L* 100, a* = b* = 0.
  const double x = (0.4124 * rl + 0.3576 * gl + 0.1805 * bl) / (0.4124 + 0.3576 + 0.1805);
  const double y = 0.2126 * rl + 0.7152 * gl + 0.0722 * bl;
  const double z = (0.0193 * rl + 0.1192 * gl + 0.9505 * bl) / (0.0193 + 0.1192 + 0.9505);
  const double fx = lab_f(x), fy = lab_f(y), fz = lab_f(z);
  lab[0] = 116 * fy - 16;
  lab[1] = 500 * (fx - fy);
  lab[2] = 200 * (fy - fz);
}

const std::vector<double>& candidate_bandwidths() {
  static const std::vector<double> sigmas = {4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 40};
  return sigmas;
}

void name_probabilities(const std::vector<LabelledSample>& samples, double sigma, const double lab[3],
                        double out[kColorNameCount], const LabelledSample* held_out) {
  const auto skipped = [held_out](const LabelledSample& s) {
    return held_out && (s.group == held_out->group || (s.r == held_out->r && s.g == held_out->g && s.b == held_out->b));
  };
  // Log-sum-exp per class so that colours far from every sample still get a defined vector (it
  // tends to the nearest class, as a nearest-neighbour rule would).
  double largest[kColorNameCount];
  std::fill_n(largest, kColorNameCount, -std::numeric_limits<double>::infinity());
  const double inverse_two_variance = 1.0 / (2 * sigma * sigma);
  std::vector<double> exponents(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const LabelledSample& s = samples[k];
    if (skipped(s)) continue;
    exponents[k] = -squared_distance(lab, s.lab) * inverse_two_variance;
    largest[s.label] = std::max(largest[s.label], exponents[k]);
  }
  double sums[kColorNameCount] = {};
  bool present[kColorNameCount] = {};
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const LabelledSample& s = samples[k];
    if (skipped(s)) continue;
    sums[s.label] += std::exp(exponents[k] - largest[s.label]);
    present[s.label] = true;
  }
  double log_density[kColorNameCount];
  double best = -std::numeric_limits<double>::infinity();
  for (int c = 0; c < kColorNameCount; ++c) {
    log_density[c] = present[c] ? largest[c] + std::log(sums[c]) : -std::numeric_limits<double>::infinity();
    best = std::max(best, log_density[c]);
  }
  double total = 0;
  for (int c = 0; c < kColorNameCount; ++c) {
    out[c] = std::isfinite(log_density[c]) ? std::exp(log_density[c] - best) : 0.0;
    total += out[c];
  }
  for (int c = 0; c < kColorNameCount; ++c) out[c] /= total;
}

std::vector<BandwidthScore> leave_one_out_scores(const std::vector<LabelledSample>& samples) {
  std::vector<BandwidthScore> scores;
  for (const double sigma : candidate_bandwidths()) {
    BandwidthScore score;
    score.sigma = sigma;
    double log_sum = 0;
    for (const LabelledSample& s : samples) {
      double p[kColorNameCount];
      name_probabilities(samples, sigma, s.lab, p, &s);
      const int top = static_cast<int>(std::max_element(p, p + kColorNameCount) - p);
      score.correct += top == s.label;
      ++score.samples;
      // Floor: a held-out sample whose class has no other sample gets probability 0.
      log_sum += std::log(std::max(p[s.label], 1e-12));
    }
    score.mean_log_probability = log_sum / std::max(score.samples, 1);
    scores.push_back(score);
  }
  return scores;
}

double select_bandwidth(const std::vector<BandwidthScore>& scores) {
  VP_CHECK(!scores.empty(), "no bandwidth scores");
  const BandwidthScore* best = &scores.front();
  for (const BandwidthScore& s : scores) {
    if (s.correct > best->correct ||
        (s.correct == best->correct && s.mean_log_probability > best->mean_log_probability)) {
      best = &s;
    }
  }
  return best->sigma;
}

Derivation derive_color_names(const std::filesystem::path& rgb_txt) {
  Derivation d;
  d.colours = read_x11_colours(rgb_txt);
  d.samples = label_x11_colours(d.colours);
  std::set<int> labels_present;
  for (const LabelledSample& s : d.samples) labels_present.insert(s.label);
  VP_CHECK(static_cast<int>(labels_present.size()) == kColorNameCount,
           "X11 colour names '" << rgb_txt.string() << "': only " << labels_present.size()
                                << " of the 11 basic colour names have a labelled colour");
  d.bandwidth_scores = leave_one_out_scores(d.samples);
  d.sigma = select_bandwidth(d.bandwidth_scores);
  d.csv.reserve(static_cast<std::size_t>(kColorTableRows) * 80);
  for (int row = 0; row < kColorTableRows; ++row) {
    // The bin's centre: bin k covers 8k..8k+7.
    const double r = 8 * (row % kColorBinsPerChannel) + 3.5;
    const double g = 8 * (row / kColorBinsPerChannel % kColorBinsPerChannel) + 3.5;
    const double b = 8 * (row / (kColorBinsPerChannel * kColorBinsPerChannel)) + 3.5;
    double lab[3];
    srgb_to_lab(r, g, b, lab);
    double p[kColorNameCount];
    name_probabilities(d.samples, d.sigma, lab, p);
    append_row(d.csv, p);
  }
  return d;
}

}  // namespace visionpipe::hogcn
