/// @file
/// Umbrella header of io/: the wire codecs (raw doubles, framed, DENSO b-CAP), the POSIX UDP and
/// TCP sockets, the feature channel, the joint-command writers, the b-CAP session and the
/// fixed-rate loop (the simulated RC8 is the simulator's: parallax/sim.hpp). Separate from
/// `parallax/parallax.hpp` because it needs POSIX sockets.
#pragma once

#include "parallax/io/bcap.hpp"
#include "parallax/io/bcap_session.hpp"
#include "parallax/io/feature_channel.hpp"
#include "parallax/io/framed.hpp"
#include "parallax/io/joint_command_writer.hpp"
#include "parallax/io/joint_writer.hpp"
#include "parallax/io/raw_doubles.hpp"
#include "parallax/io/rt_loop.hpp"
#include "parallax/io/tcp_socket.hpp"
#include "parallax/io/udp_socket.hpp"
#include "parallax/io/wire.hpp"
#include "parallax/parallax.hpp"
