/// @file
/// Where the vision front end's images come from: one interface, `FrameSource`, for live
/// cameras, recorded video and image sequences (each one class), and `ImageSequence`, a
/// recorded sequence in the EuRoC / ASL dataset layout that many robotics datasets and
/// recorders use:
///
///     DIR/data.csv     #timestamp [ns],filename        (the header line, then one row a frame)
///                      1403636579763555584,1403636579763555584.png
///     DIR/data/…       the images
///
/// A stereo recording is two of them, `cam0` (left) and `cam1` (right), paired by time
/// (vision/stereo_pairing.hpp). Without OpenCV the images must be PGM/PPM; with it
/// (vision/opencv_capture.hpp) any format OpenCV reads. The live and video sources are in
/// vision/opencv_capture.hpp.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "parallax/vision/image.hpp"
#include "parallax/vision/pnm.hpp"

namespace parallax::vision {

/// One captured image and when it was captured.
struct Frame {
  Image image;
  /// Capture time [ns] on the source's clock: the timestamp file's for a recording, the
  /// driver's (or the monotonic clock's, see the source) for a live camera.
  std::int64_t capture_ns = 0;
  long index = -1;  ///< the frame's number from the source's start (0, 1, …)
};

/// What `FrameSource::next` gave.
enum class SourceStatus : std::uint8_t {
  ok,             ///< a frame
  end_of_stream,  ///< a recording ended: no more frames
  no_frame,       ///< a live source delivered none within its timeout (try again)
  failed,         ///< a corrupt frame or a device error: `error()` says what; the source is done
};

constexpr const char* to_string(SourceStatus s) noexcept {
  switch (s) {
    case SourceStatus::ok:
      return "ok";
    case SourceStatus::end_of_stream:
      return "end_of_stream";
    case SourceStatus::no_frame:
      return "no_frame";
    case SourceStatus::failed:
      return "failed";
  }
  return "?";
}

/// A source that cannot be opened (missing, busy, unsupported, a bad timestamp file);
/// `what()` names the source and the problem.
class SourceError : public std::runtime_error {
 public:
  SourceError(const std::string& source, const std::string& problem)
      : std::runtime_error("parallax::vision: " + source + ": " + problem) {}
};

namespace detail {

/// Calls `row(where, line)` for each data line of the timestamp file `path` ("FILE line N"
/// as `where`): CR line ends stripped, blank lines skipped, a line starting with '#' taken
/// as the header. A data line before any header throws `SourceError` naming `header`.
template <class Row>
void for_each_timestamp_row(const std::string& source, const std::string& path, const char* header,
                            Row&& row) {
  std::ifstream in(path);
  if (!in) throw SourceError(source, "cannot read the timestamp file " + path);
  std::string line;
  int line_no = 0;
  bool seen_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {  // the header (or a comment)
      seen_header = true;
      continue;
    }
    const std::string where = path + " line " + std::to_string(line_no);
    if (!seen_header)
      throw SourceError(source, where + ": no '" + std::string(header) + "' header");
    row(where, line);
  }
}

/// `text` as a time in ns (decimal digits, ≥ 0), or `SourceError` at `where`.
inline std::int64_t timestamp_ns(const std::string& source, const std::string& where,
                                 const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const long long ns = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || ns < 0)
    throw SourceError(source, where + ": '" + text + "' is not a timestamp in ns (≥ 0)");
  return ns;
}

}  // namespace detail

/// The interface of every frame source. `next` fills `out` with the next frame; once it has
/// returned end_of_stream or failed, it keeps returning it.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual SourceStatus next(Frame& out) = 0;
  /// What the source is ("images:/data/cam0", "video:left.avi", "v4l2:/dev/video0").
  virtual const std::string& name() const noexcept = 0;
  /// After `failed`, why (naming the source and the frame).
  const std::string& error() const noexcept { return error_; }

 protected:
  std::string error_;
};

/// Reads an image file; `read_pnm` by default, `read_image` (any format) with OpenCV.
using ImageReader = std::function<Image(const std::string& path)>;

/// A recorded sequence in the EuRoC / ASL layout (above). Opening reads and checks the whole
/// `data.csv` (a bad row is refused with the file, the line and the reason, and nothing is
/// opened); each `next` reads one image, which allocates (a recording is not a real-time
/// source). Times must not go back; two equal times are allowed.
class ImageSequence : public FrameSource {
 public:
  struct Entry {
    std::int64_t capture_ns;
    std::string file;  ///< the path of the image
  };

  explicit ImageSequence(const std::string& dir, ImageReader reader = read_pnm)
      : name_("images:" + dir), reader_(std::move(reader)) {
    const std::string csv = dir + "/data.csv";
    if (!std::ifstream(csv))
      throw SourceError(name_, "no " + csv + " (the EuRoC layout: data.csv and data/)");
    detail::for_each_timestamp_row(
        name_, csv, "#timestamp [ns],filename",
        [&](const std::string& where, const std::string& line) {
          const std::size_t comma = line.find(',');
          if (comma == std::string::npos)
            throw SourceError(name_, where + ": expected 'timestamp_ns,filename'");
          std::string file = line.substr(comma + 1);
          while (!file.empty() && file.front() == ' ') file.erase(file.begin());
          const std::int64_t ns = detail::timestamp_ns(name_, where, line.substr(0, comma));
          if (file.empty() || file.find(',') != std::string::npos)
            throw SourceError(name_, where + ": expected one file name after the timestamp");
          if (!entries_.empty() && ns < entries_.back().capture_ns)
            throw SourceError(name_, where + ": the time goes back (" + std::to_string(ns) +
                                         " after " + std::to_string(entries_.back().capture_ns) +
                                         ")");
          const std::string path = dir + "/data/" + file;
          if (!std::ifstream(path))
            throw SourceError(name_, where + ": the image " + path + " does not exist");
          entries_.push_back({ns, path});
        });
    if (entries_.empty()) throw SourceError(name_, csv + " lists no frame");
  }

  SourceStatus next(Frame& out) override {
    if (done_ != SourceStatus::ok) return done_;
    if (next_ >= entries_.size()) return done_ = SourceStatus::end_of_stream;
    const Entry& e = entries_[next_];
    try {
      out.image = reader_(e.file);
    } catch (const std::exception& ex) {
      error_ = name_ + ": frame " + std::to_string(next_) + ": " + ex.what();
      return done_ = SourceStatus::failed;
    }
    out.capture_ns = e.capture_ns;
    out.index = static_cast<long>(next_);
    ++next_;
    return SourceStatus::ok;
  }

  const std::string& name() const noexcept override { return name_; }
  const std::vector<Entry>& entries() const noexcept { return entries_; }

 private:
  std::string name_;
  ImageReader reader_;
  std::vector<Entry> entries_;
  std::size_t next_ = 0;
  SourceStatus done_ = SourceStatus::ok;
};

}  // namespace parallax::vision
