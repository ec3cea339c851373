#pragma once
// The MP4 writer moved to src/video (target formsim_video, namespace formsim::video); include
// "video/video_writer.h" and link formsim_video. This forwarding header keeps the old name
// compiling until its last user (eval/trial.cc) switches.
#include "video/video_writer.h"

namespace formsim::io {
using video::VideoWriter;
}  // namespace formsim::io
