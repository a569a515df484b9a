#pragma once
// An H.264 MP4 file from RGB frames, through Debian's FFmpeg libraries (libavcodec's libx264
// encoder, libavformat's mp4 muxer, libswscale for the colour conversion).
#include <cstdint>
#include <memory>
#include <string>

namespace gnbench {

class Mp4Encoder {
 public:
  // Opens `path` for a film of `width` x `height` (both even) at `fps` frames a second. Throws
  // std::runtime_error naming the path and FFmpeg's reason when it cannot.
  Mp4Encoder(const std::string& path, int width, int height, double fps);
  ~Mp4Encoder();  // finishes the file when Finish was not called (errors then go unreported)
  Mp4Encoder(const Mp4Encoder&) = delete;
  Mp4Encoder& operator=(const Mp4Encoder&) = delete;
  // One frame, 4 bytes a pixel in memory order B, G, R, A (cairo's ARGB32 on little-endian),
  // rows `stride` bytes apart.
  void Add(const uint8_t* bgra, int stride);
  // Flushes the encoder and writes the file's index. Throws std::runtime_error on failure.
  void Finish();
  int frames() const { return frames_; }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::string path_;
  int frames_ = 0;
  bool finished_ = false;
  void Drain(bool flush);
};

}  // namespace gnbench
