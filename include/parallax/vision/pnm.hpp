/// @file
/// Binary PGM (P5) and PPM (P6) files, read and written with no dependency.
/// Reading validates everything (Netpbm's format: magic, whitespace, `#` comments, width,
/// height, maxval, exactly one whitespace byte, then width · height · channels samples):
/// any problem — a missing file, another magic, a size ≤ 0 or beyond the limits, a maxval
/// outside 1…255, a sample above maxval, fewer or more bytes than the header says — throws
/// `ImageFileError` naming the file and the problem, and nothing is returned half-read.
/// Samples of a maxval below 255 are scaled to 0…255 (rounded). Not for the per-frame path.
#pragma once

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "parallax/vision/image.hpp"

namespace parallax::vision {

/// An image file that cannot be read or written; `what()` names the file and the problem.
class ImageFileError : public std::runtime_error {
 public:
  ImageFileError(const std::string& file, const std::string& problem)
      : std::runtime_error("parallax::vision: " + file + ": " + problem) {}
};

/// The largest width or height read (pixels), and the largest image (pixels).
constexpr int kMaxPnmSide = 1 << 15;
constexpr long long kMaxPnmPixels = 1LL << 28;

namespace detail {

inline bool pnm_space(std::uint8_t c) noexcept {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// Skips whitespace and comments from `pos`, then reads a decimal number (≤ 2^31 − 1).
inline long long pnm_number(const std::uint8_t* d, std::size_t n, std::size_t& pos,
                            const std::string& name, const char* what) {
  while (pos < n) {
    if (pnm_space(d[pos])) {
      ++pos;
    } else if (d[pos] == '#') {
      while (pos < n && d[pos] != '\n' && d[pos] != '\r') ++pos;
    } else {
      break;
    }
  }
  if (pos >= n) throw ImageFileError(name, std::string("header ends before the ") + what);
  if (d[pos] < '0' || d[pos] > '9')
    throw ImageFileError(name,
                         std::string("the ") + what + " is not a non-negative decimal number");
  long long v = 0;
  while (pos < n && d[pos] >= '0' && d[pos] <= '9') {
    v = v * 10 + (d[pos] - '0');
    if (v > 2147483647LL) throw ImageFileError(name, std::string("the ") + what + " is too large");
    ++pos;
  }
  return v;
}

}  // namespace detail

/// Decodes a P5 or P6 file held in memory; `name` is used in error messages.
inline Image decode_pnm(const std::uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 2 || data[0] != 'P')
    throw ImageFileError(name, "not a PNM file (it does not start with P5 or P6)");
  PixelFormat format;
  if (data[1] == '5') {
    format = PixelFormat::gray8;
  } else if (data[1] == '6') {
    format = PixelFormat::rgb8;
  } else if (data[1] >= '1' && data[1] <= '4') {
    throw ImageFileError(name,
                         std::string("P") + char(data[1]) +
                             " (ASCII or bitmap PNM) is not supported: only binary P5 and P6");
  } else {
    throw ImageFileError(name, "not a PNM file (it does not start with P5 or P6)");
  }
  std::size_t pos = 2;
  if (pos >= size || !(detail::pnm_space(data[pos]) || data[pos] == '#'))
    throw ImageFileError(name, "no whitespace after the magic number");
  const long long w = detail::pnm_number(data, size, pos, name, "width");
  const long long h = detail::pnm_number(data, size, pos, name, "height");
  const long long maxval = detail::pnm_number(data, size, pos, name, "maxval");
  if (w <= 0 || h <= 0)
    throw ImageFileError(
        name, "size " + std::to_string(w) + " x " + std::to_string(h) + " is not positive");
  if (w > kMaxPnmSide || h > kMaxPnmSide || w * h > kMaxPnmPixels)
    throw ImageFileError(name, "size " + std::to_string(w) + " x " + std::to_string(h) +
                                   " is beyond the limits (" + std::to_string(kMaxPnmSide) +
                                   " per side, " + std::to_string(kMaxPnmPixels) + " pixels)");
  if (maxval < 1 || maxval > 255)
    throw ImageFileError(name,
                         "maxval " + std::to_string(maxval) +
                             (maxval > 255 ? " (16-bit samples) is not supported: only 1...255"
                                           : " is not in 1...255"));
  if (pos >= size || !detail::pnm_space(data[pos]))
    throw ImageFileError(name, "no single whitespace byte after the maxval");
  ++pos;  // exactly one whitespace byte, then the samples
  const int c = channels(format);
  const std::size_t expected = static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * c;
  const std::size_t have = size - pos;
  if (have < expected)
    throw ImageFileError(name, "truncated: " + std::to_string(have) + " of " +
                                   std::to_string(expected) + " bytes of pixel data");
  if (have > expected)
    throw ImageFileError(
        name, std::to_string(have - expected) +
                  " bytes after the pixel data (several images in one file are not supported)");
  Image img(static_cast<int>(w), static_cast<int>(h), format);
  for (std::size_t i = 0; i < expected; ++i) {
    const unsigned s = data[pos + i];
    if (s > maxval)
      throw ImageFileError(name, "sample " + std::to_string(s) + " at byte " +
                                     std::to_string(pos + i) + " exceeds maxval " +
                                     std::to_string(maxval));
    img.pixels[i] = maxval == 255 ? static_cast<std::uint8_t>(s)
                                  : static_cast<std::uint8_t>((s * 255 + maxval / 2) / maxval);
  }
  return img;
}

/// Reads a binary PGM (grey) or PPM (RGB) file.
inline Image read_pnm(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ImageFileError(path, "cannot be opened");
  f.seekg(0, std::ios::end);
  const std::streamoff n = f.tellg();
  if (n < 0) throw ImageFileError(path, "cannot be read");
  // The header of the largest image allowed plus its samples: anything longer is refused
  // before it is read into memory.
  if (n > 3 * kMaxPnmPixels + 4096) throw ImageFileError(path, "is larger than any image allowed");
  f.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(n));
  if (n > 0 && !f.read(reinterpret_cast<char*>(bytes.data()), n))
    throw ImageFileError(path, "cannot be read");
  return decode_pnm(bytes.data(), bytes.size(), path);
}

/// The bytes of a binary PNM of `img`: P5 for grey, P6 for RGB and BGR (BGR written as RGB).
/// Throws `ImageFileError` (named `name`) for an invalid view.
inline std::vector<std::uint8_t> encode_pnm(const ImageView& img,
                                            const std::string& name = "image") {
  if (img.check() != Status::ok)
    throw ImageFileError(
        name, "invalid image view (no data, a size <= 0 or a stride shorter than a row)");
  const std::string header = std::string(img.format == PixelFormat::gray8 ? "P5" : "P6") + "\n" +
                             std::to_string(img.width) + " " + std::to_string(img.height) +
                             "\n255\n";
  const int c = channels(img.format);
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.reserve(header.size() + static_cast<std::size_t>(img.width) * img.height * c);
  for (int v = 0; v < img.height; ++v) {
    const std::uint8_t* p = img.row(v);
    for (int u = 0; u < img.width; ++u, p += c) {
      if (img.format == PixelFormat::bgr8) {
        out.push_back(p[2]);
        out.push_back(p[1]);
        out.push_back(p[0]);
      } else {
        for (int k = 0; k < c; ++k) out.push_back(p[k]);
      }
    }
  }
  return out;
}

/// Writes `img` to `path` (P5 or P6, see `encode_pnm`).
inline void write_pnm(const std::string& path, const ImageView& img) {
  const std::vector<std::uint8_t> bytes = encode_pnm(img, path);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw ImageFileError(path, "cannot be opened for writing");
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  f.close();
  if (!f) throw ImageFileError(path, "could not be written completely");
}

}  // namespace parallax::vision
