// Movies through FFmpeg's libraries (libavformat, libavcodec, libswscale): 8-bit sRGB frames in,
// an .mp4, .mkv or .webm out, reproducibly and atomically.
//
//   frames (any order) → reorder buffer (bounded) → sRGB→YUV 4:2:0 (BT.709) → encoder → muxer
//                                                                     → temporary → renamed
//
// Reproducible: one encoder thread, the bit-exact flags of codec, muxer and scaler, and
// timestamps that count frames (pts = k), never the clock, so the same frames give the same
// bytes. Interrupted or destroyed before finish(), the temporary is removed: no partial movie.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace gt::tracer {

class VideoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whether the path names a movie: .mp4, .mkv or .webm (any case).
bool isMovieFile(const std::filesystem::path& path);

// The encoder "auto" picks for the container: libvpx-vp9 for .webm, libx264 otherwise.
std::string resolveVideoCodec(const std::filesystem::path& path, const std::string& codec);

// The encoders of the usual list (H.264, H.265, VP8, VP9, AV1, MPEG-4, FFV1) that this build of
// libavcodec has, comma-separated: for messages.
std::string availableVideoEncoders();

class VideoWriter {
 public:
  // Frames held waiting for an earlier one, by default: a few frames of 4K RGB (25 MB each).
  static constexpr std::size_t kDefaultBufferFrames = 8;

  // Throws VideoError, naming the key to change, for an odd width or height (4:2:0 chroma
  // halves both), an encoder this libavcodec lacks or the container refuses, or a CRF out of
  // the encoder's range; scene::OutputError when the file cannot be opened.
  VideoWriter(const std::filesystem::path& path, int width, int height,
              const scene::VideoSettings& settings, double fps,
              std::size_t bufferFrames = kDefaultBufferFrames);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Frame `index` (0 is the movie's first) as width × height RGB, 8 bits each, sRGB, top row
  // first. A frame ahead of its turn waits in the buffer; throws VideoError when the buffer is
  // full, when the index was given before, or when `rgb` has the wrong size.
  void add(std::size_t index, std::vector<unsigned char> rgb);
  // All frames 0 .. n-1 given: flushes the encoder, writes the trailer and renames the file
  // into place. Throws VideoError when a frame is still missing.
  void finish();

  const std::string& codec() const;
  std::size_t framesEncoded() const;
  std::size_t peakBufferedFrames() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace gt::tracer
