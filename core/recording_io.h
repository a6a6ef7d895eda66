#pragma once
// A whole Recording (samples with contact forces, pose and fingers; frames) as one compact binary
// file, for the GUI's crash recovery. Layout (all little-endian):
//   "RHEOREC\n"  u32 version  u64 sampleCount  samples...  u64 frameCount  frames...  "END\n"
//   sample: t rms area areaError boundaryError px py theta (f64), u32 n + n * (fx fy) (f64),
//           u32 m + m * (x y fx fy normal tangential (f64), slip u8)
//   frame:  t (f64), then nodes, tension, armAngles, fingers: each u32 n + n * f32
// Doubles and floats are stored bit for bit, so a round trip is exact (NaN included).
// Reading checks every count against the bytes that are left before allocating, so a truncated or
// corrupt file is refused with a RecordingFormatError and never makes an absurd allocation.
#include "core/recording.h"

#include <stdexcept>
#include <string>
#include <string_view>

namespace rheo {

inline constexpr int kRecordingFormatVersion = 1;

class RecordingFormatError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

std::string encodeRecording(const Recording& recording);
/// Throws RecordingFormatError: wrong magic, unsupported version, truncated, bad count, trailing bytes.
Recording decodeRecording(std::string_view bytes);

/// Writes the file atomically (writeFileAtomically). Throws std::runtime_error.
void saveRecording(const Recording& recording, const std::string& path);
/// Throws RecordingFormatError, also when the file cannot be read; the message starts with the path.
Recording loadRecording(const std::string& path);

}  // namespace rheo
