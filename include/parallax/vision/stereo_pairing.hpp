/// @file
/// Stereo frame pairing by capture time, for two cameras that are not synchronised (two USB
/// cameras, each free-running at its own clock). Frames of each camera arrive in their own
/// time order; a left and a right frame make a pair when their capture times differ by at most
/// the tolerance, and the pair's capture time is the later of the two. A frame that can no
/// longer pair — every frame of the other camera already seen or still to come is farther than
/// the tolerance — is dropped and counted, never mixed into a pair with the wrong partner.
///
/// The default tolerance is half the frame period: every frame then pairs with the nearest
/// frame of the other camera, and no frame can pair with two. Two free-running cameras at one
/// nominal rate keep an arbitrary phase offset in [0, T/2] between nearest frames, so a smaller
/// tolerance would refuse every pair at some offsets; what a skew costs is the target's motion
/// over it (5 cm/s × 16.7 ms = 0.8 mm at 30 Hz), which the servo's pair check by triangulation
/// sees as a ray residual. `PairingStats` reports the skews.
///
/// Allocation-free and `noexcept` after construction: frames are moved through fixed rings.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace parallax::vision {

/// Which camera of the pair a frame came from.
enum class Side : std::uint8_t { left, right };

/// What the pairer has done since its start.
struct PairingStats {
  long pairs = 0;                ///< pairs made
  long dropped_left = 0;         ///< left frames dropped unpaired
  long dropped_right = 0;        ///< right frames dropped unpaired
  long out_of_order = 0;         ///< frames refused: older than the last of their own camera
  std::int64_t max_skew_ns = 0;  ///< the largest |t_left − t_right| of a pair [ns]
  double sum_skew_ns = 0;        ///< Σ |t_left − t_right| over the pairs [ns]
  /// The mean |t_left − t_right| of the pairs [ns] (0 before any).
  double mean_skew_ns() const noexcept {
    return pairs > 0 ? sum_skew_ns / static_cast<double>(pairs) : 0.0;
  }
};

/// A left and a right frame paired, at the later of their capture times.
template <class T>
struct StereoPair {
  T left{}, right{};
  std::int64_t left_ns = 0, right_ns = 0;
  std::int64_t capture_ns = 0;  ///< max(left_ns, right_ns)
};

/// Pairs frames of type `T` (an index, an image, a detection) by capture time. Up to
/// `Capacity` frames of one camera wait for the other's; beyond, the oldest is dropped (a
/// camera that stopped delivering does not hold the other's frames without bound).
template <class T, std::size_t Capacity = 8>
class StereoPairer {
  static_assert(Capacity >= 1, "parallax::vision::StereoPairer: Capacity must be at least 1");
  static_assert(std::is_nothrow_move_constructible_v<T> && std::is_nothrow_move_assignable_v<T> &&
                    std::is_nothrow_default_constructible_v<T>,
                "parallax::vision::StereoPairer: frames move through noexcept push and pop, so T "
                "must move (and default-construct) without throwing");

 public:
  /// `tolerance_ns` > 0: the largest |t_left − t_right| of a pair.
  explicit StereoPairer(std::int64_t tolerance_ns) : tolerance_ns_(tolerance_ns) {
    if (!(tolerance_ns > 0))
      throw std::invalid_argument("parallax::vision::StereoPairer: tolerance must be > 0 ns");
  }
  /// The default tolerance for cameras at `frame_rate_hz`: half the frame period.
  static StereoPairer for_frame_rate(double frame_rate_hz) {
    if (!(frame_rate_hz > 0 && frame_rate_hz <= 1e6))
      throw std::invalid_argument(
          "parallax::vision::StereoPairer: frame rate must be in (0, 1e6] Hz");
    return StereoPairer(static_cast<std::int64_t>(0.5e9 / frame_rate_hz));
  }

  /// Offers a frame captured at `capture_ns`. False (and counted in `out_of_order`) if it is
  /// older than the last frame offered for the same camera: each camera's frames must come in
  /// their own time order.
  bool push(Side side, std::int64_t capture_ns, T frame) noexcept {
    Ring& r = ring(side);
    if (r.seen && capture_ns < r.last_ns) {
      ++stats_.out_of_order;
      return false;
    }
    r.seen = true;
    r.last_ns = capture_ns;
    if (r.size == Capacity) {  // the other camera is silent: drop this camera's oldest
      r.pop();
      ++dropped(side);
    }
    r.push(capture_ns, std::move(frame));
    return true;
  }

  /// Takes the next pair, oldest first; false when none can be made yet. Frames that can no
  /// longer pair are dropped on the way.
  bool pop(StereoPair<T>& out) noexcept {
    while (left_.size > 0 && right_.size > 0) {
      const std::int64_t tl = left_.front_ns(), tr = right_.front_ns();
      const std::int64_t skew = tl > tr ? tl - tr : tr - tl;
      if (skew <= tolerance_ns_) {
        out.left_ns = tl;
        out.right_ns = tr;
        out.capture_ns = tl > tr ? tl : tr;
        out.left = left_.pop();
        out.right = right_.pop();
        ++stats_.pairs;
        stats_.sum_skew_ns += static_cast<double>(skew);
        if (skew > stats_.max_skew_ns) stats_.max_skew_ns = skew;
        return true;
      }
      // The earlier frame is farther than the tolerance from the other camera's earliest, so
      // from every later one too: it can never pair.
      if (tl < tr) {
        (void)left_.pop();
        ++stats_.dropped_left;
      } else {
        (void)right_.pop();
        ++stats_.dropped_right;
      }
    }
    return false;
  }

  /// Frames of `side` waiting for a partner.
  std::size_t waiting(Side side) const noexcept {
    return side == Side::left ? left_.size : right_.size;
  }
  const PairingStats& stats() const noexcept { return stats_; }
  std::int64_t tolerance_ns() const noexcept { return tolerance_ns_; }

 private:
  struct Ring {
    std::array<T, Capacity> frames{};
    std::array<std::int64_t, Capacity> ns{};
    std::size_t head = 0, size = 0;
    std::int64_t last_ns = 0;
    bool seen = false;
    std::int64_t front_ns() const noexcept { return ns[head]; }
    void push(std::int64_t t, T&& f) noexcept {
      const std::size_t i = (head + size) % Capacity;
      ns[i] = t;
      frames[i] = std::move(f);
      ++size;
    }
    T pop() noexcept {
      T f = std::move(frames[head]);
      head = (head + 1) % Capacity;
      --size;
      return f;
    }
  };
  Ring& ring(Side s) noexcept { return s == Side::left ? left_ : right_; }
  long& dropped(Side s) noexcept {
    return s == Side::left ? stats_.dropped_left : stats_.dropped_right;
  }

  std::int64_t tolerance_ns_;
  Ring left_, right_;
  PairingStats stats_;
};

}  // namespace parallax::vision
