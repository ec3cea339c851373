#pragma once
// H.264 MP4 at simulation time (one frame per control tick at the control rate), written through
// OpenCV's FFmpeg back end to a temporary file that is renamed into place by close(). The encoder
// is in the module libformsim_videoio.so (videoio_module.h), opened with the first writer.
#include <filesystem>
#include <memory>

#include "core/image.h"

namespace formsim::video {

class VideoWriter {
 public:
  // Throws formsim::Error when no H.264 encoder can be opened or the video module is missing
  // (the message says where it was looked for).
  VideoWriter(const std::filesystem::path& path, int width_px, int height_px, double fps);
  ~VideoWriter();  // closes (and renames) if close() was not called
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  void write(const ImageRgba& frame);  // frame size must match
  void close();
  int frames_written() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace formsim::video
