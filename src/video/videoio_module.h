#pragma once
// The C interface of libformsim_videoio.so, the one library that links OpenCV's videoio (FFmpeg
// and about 240 shared libraries with it). video_writer.cc opens it for the first video a process
// writes, so that no other process maps those libraries. C types only: no exception and no C++
// type crosses the boundary.
#include <cstdint>

extern "C" {

inline constexpr int kFormsimVideoioAbi = 1;  // bump on any change below

struct FormsimVideoio {
  int abi;  // kFormsimVideoioAbi of the module
  // A writer of an H.264 (avc1) MP4 at `path`; null when no encoder opens.
  void* (*open)(const char* path, int width_px, int height_px, double fps);
  // One frame of width_px * height_px * 4 RGBA bytes, tightly packed; 0 when written.
  int (*write_rgba)(void* writer, const std::uint8_t* rgba);
  // Finishes the file and frees the writer.
  void (*release)(void* writer);
  // The frames the video at `path` holds as a reader counts them; -1 when it cannot be opened.
  int (*count_frames)(const char* path);
};

// The module's one exported symbol.
const FormsimVideoio* formsim_videoio(void);
using FormsimVideoioEntry = const FormsimVideoio* (*)();

}  // extern "C"
