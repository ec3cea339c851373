// libformsim_videoio.so: OpenCV's FFmpeg writer and reader behind videoio_module.h.
#include "video/videoio_module.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace {

struct Writer {
  cv::VideoWriter writer;
  cv::Mat bgr;
  int width_px = 0, height_px = 0;
};

void* open_writer(const char* path, int width_px, int height_px, double fps) {
  try {
    auto* w = new Writer;
    w->width_px = width_px;
    w->height_px = height_px;
    if (!w->writer.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                        cv::Size(width_px, height_px), true) ||
        !w->writer.isOpened()) {
      delete w;
      return nullptr;
    }
    return w;
  } catch (...) {
    return nullptr;
  }
}

int write_rgba(void* writer, const std::uint8_t* rgba) {
  try {
    auto* w = static_cast<Writer*>(writer);
    const cv::Mat m(w->height_px, w->width_px, CV_8UC4, const_cast<std::uint8_t*>(rgba));
    cv::cvtColor(m, w->bgr, cv::COLOR_RGBA2BGR);
    w->writer.write(w->bgr);
    return 0;
  } catch (...) {
    return 1;
  }
}

void release(void* writer) {
  auto* w = static_cast<Writer*>(writer);
  try {
    w->writer.release();
  } catch (...) {
    // The caller reads the file back to see whether it is whole.
  }
  delete w;
}

int count_frames(const char* path) {
  try {
    cv::VideoCapture cap;
    if (!cap.open(path, cv::CAP_FFMPEG) || !cap.isOpened()) return -1;
    return static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT));
  } catch (...) {
    return -1;
  }
}

const FormsimVideoio kApi{kFormsimVideoioAbi, open_writer, write_rgba, release, count_frames};

}  // namespace

extern "C" __attribute__((visibility("default"))) const FormsimVideoio* formsim_videoio(void) {
  return &kApi;
}
