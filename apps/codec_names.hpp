// The programs' `--codec` names: each codec type's kName, mapped to the run-time choice of
// io::BuiltinCodec. A program that offers another protocol adds it here, not in the library.
#pragma once

#include <parallax/io/joint_command_writer.hpp>
#include <string>

namespace cli {

inline const char* codec_name(parallax::io::Codec c) noexcept {
  using namespace parallax::io;
  return c == Codec::raw      ? RawCodec::kName
         : c == Codec::framed ? FramedCodec::kName
                              : BcapCodec::kName;
}

inline bool parse_codec_name(const std::string& s, parallax::io::Codec* c) noexcept {
  using namespace parallax::io;
  for (Codec k : {Codec::raw, Codec::framed, Codec::bcap}) {
    if (s == codec_name(k)) {
      *c = k;
      return true;
    }
  }
  return false;
}

}  // namespace cli
