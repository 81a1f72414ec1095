/// @file
/// Marker colours from a small text file (`parallax_pixels --markers FILE`). One
/// marker per line, in feature-point order:
///
///     # name  R   G   B   [rgb_tolerance  hue_tolerance_deg  min_saturation  min_value]
///     red     255 0   0
///     orange  255 128 0   50  12  0.6  0.2
///
/// Fields are separated by spaces, tabs or commas; `#` starts a comment; blank lines are
/// skipped; omitted tolerances take `MarkerColor`'s defaults. Any problem — a missing or extra
/// field, a number that does not parse or is out of range, a grey colour, no marker at all, a
/// file that is not there — throws `MarkerFileError` naming the file, the line and the field.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/vision/color.hpp"

namespace parallax::vision {

class MarkerFileError : public std::runtime_error {
 public:
  explicit MarkerFileError(const std::string& what)
      : std::runtime_error("parallax::vision: " + what) {}
};

namespace detail {
inline std::string text_of(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace detail

/// Parses the text of a marker file; `name` is used in error messages.
inline std::vector<MarkerColor> parse_marker_colors(const std::string& text,
                                                    const std::string& name) {
  std::vector<MarkerColor> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  const char* fields[] = {
      "name", "R", "G", "B", "rgb_tolerance", "hue_tolerance_deg", "min_saturation", "min_value"};
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    for (char& c : line)
      if (c == ',' || c == '\t' || c == '\r') c = ' ';
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    const std::string where = name + ":" + std::to_string(number) + ": ";
    if (tok.size() != 4 && tok.size() != 8)
      throw MarkerFileError(where +
                            "expected 4 fields (name R G B) or 8 (with the four tolerances), got " +
                            std::to_string(tok.size()));
    auto number_of = [&](std::size_t i, double lo, double hi) {
      char* end = nullptr;
      const double v = std::strtod(tok[i].c_str(), &end);
      if (end == tok[i].c_str() || *end != '\0' || !(v >= lo && v <= hi))
        throw MarkerFileError(where + fields[i] + " '" + tok[i] + "' is not a number in [" +
                              detail::text_of(lo) + ", " + detail::text_of(hi) + "]");
      return v;
    };
    auto channel = [&](std::size_t i) {
      const double v = number_of(i, 0, 255);
      if (v != static_cast<int>(v))
        throw MarkerFileError(where + fields[i] + " '" + tok[i] + "' is not an integer");
      return static_cast<std::uint8_t>(v);
    };
    MarkerColor m;
    m.name = tok[0];
    m.r = channel(1);
    m.g = channel(2);
    m.b = channel(3);
    if (tok.size() == 8) {
      const double t = number_of(4, 0, 255);
      if (t != static_cast<int>(t))
        throw MarkerFileError(where + "rgb_tolerance '" + tok[4] + "' is not an integer");
      m.rgb_tolerance = static_cast<int>(t);
      m.hue_tolerance_deg = number_of(5, 0, 180);
      m.min_saturation = number_of(6, 0, 1);
      m.min_value = number_of(7, 0, 1);
    }
    try {
      m.validate();
    } catch (const std::invalid_argument& e) {
      throw MarkerFileError(where + e.what());
    }
    out.push_back(m);
  }
  if (out.empty()) throw MarkerFileError(name + ": no marker in the file");
  if (out.size() > 255) throw MarkerFileError(name + ": more than 255 markers");
  return out;
}

/// Reads a marker file (see above).
inline std::vector<MarkerColor> read_marker_colors(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw MarkerFileError(path + ": cannot be opened");
  std::stringstream ss;
  ss << f.rdbuf();
  return parse_marker_colors(ss.str(), path);
}

}  // namespace parallax::vision
