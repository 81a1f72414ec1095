/// @file
/// Deprecated header (0.1): the simulated RC8 moved to `parallax/sim/rc8_sim.hpp` and its types
/// to `parallax::sim` (CHANGELOG.md). This header includes the new one and warns.
#pragma once

#ifndef PARALLAX_NO_DEPRECATED_HEADER_WARNINGS
#pragma GCC warning "parallax/io/rc8_sim.hpp is deprecated: include parallax/sim/rc8_sim.hpp"
#endif
#include "parallax/sim/rc8_sim.hpp"

namespace parallax::io::bcap {
using Rc8Config [[deprecated("parallax::io::bcap::Rc8Config is now parallax::sim::Rc8Config")]] =
    sim::Rc8Config;
using Rc8LogEntry
    [[deprecated("parallax::io::bcap::Rc8LogEntry is now parallax::sim::Rc8LogEntry")]] =
        sim::Rc8LogEntry;
using Rc8Sim [[deprecated("parallax::io::bcap::Rc8Sim is now parallax::sim::Rc8Sim")]] =
    sim::Rc8Sim;
template <class Now>
[[deprecated("parallax::io::bcap::serve_one is now parallax::sim::serve_one")]] bool serve_one(
    UdpSocket& socket, sim::Rc8Sim& s, Now&& now, int timeout_ms,
    sim::Rc8LogEntry* log = nullptr) noexcept {
  return sim::serve_one(socket, s, std::forward<Now>(now), timeout_ms, log);
}
}  // namespace parallax::io::bcap
