#include "video/video_writer.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <system_error>

#include <unistd.h>

#include "core/diagnostics.h"

namespace formsim::video {

struct VideoWriter::Impl {
  std::filesystem::path final_path;
  std::filesystem::path partial_path;
  int width_px = 0;
  int height_px = 0;
  int frames = 0;
  bool closed = false;
  cv::VideoWriter writer;
  cv::Mat bgr;
};

namespace {

// "<stem>.tmp.<pid>.mp4": the temporary naming of io/atomic_file.h (whose stale-file sweep
// removes it after a crash), with the extension last so that FFmpeg picks the MP4 muxer.
std::filesystem::path partial_path_for(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  p.replace_filename(path.stem().string() + ".tmp." + std::to_string(::getpid()) + ".mp4");
  return p;
}

// OpenCV's writer does not report a failed write (a full disk, a file size limit): the file is
// read back and must hold every frame written, else it is incomplete.
bool complete(const std::filesystem::path& path, int frames) {
  cv::VideoCapture cap;
  if (!cap.open(path.string(), cv::CAP_FFMPEG) || !cap.isOpened()) return false;
  return static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)) == frames;
}

}  // namespace

VideoWriter::VideoWriter(const std::filesystem::path& path, int width_px, int height_px, double fps)
    : impl_(std::make_unique<Impl>()) {
  if (width_px <= 0 || height_px <= 0 || !(fps > 0.0))
    throw Error("cannot write video '" + path.string() + "': bad size " + std::to_string(width_px) +
                "x" + std::to_string(height_px) + " or rate");
  impl_->final_path = path;
  impl_->partial_path = partial_path_for(path);
  impl_->width_px = width_px;
  impl_->height_px = height_px;
  const bool opened = impl_->writer.open(impl_->partial_path.string(), cv::CAP_FFMPEG,
                                         cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps,
                                         cv::Size(width_px, height_px), true);
  if (!opened || !impl_->writer.isOpened()) {
    std::error_code ec;
    std::filesystem::remove(impl_->partial_path, ec);
    throw Error("cannot open an H.264 (avc1) video writer for '" + path.string() + "'");
  }
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() explicitly to see the error.
  }
}

void VideoWriter::write(const ImageRgba& frame) {
  if (impl_->closed) throw Error("video '" + impl_->final_path.string() + "' is closed");
  if (frame.width != impl_->width_px || frame.height != impl_->height_px ||
      frame.pixels.size() != static_cast<std::size_t>(frame.width) * frame.height * 4u)
    throw Error("video '" + impl_->final_path.string() + "': frame is " +
                std::to_string(frame.width) + "x" + std::to_string(frame.height) + ", expected " +
                std::to_string(impl_->width_px) + "x" + std::to_string(impl_->height_px));
  const cv::Mat rgba(frame.height, frame.width, CV_8UC4,
                     const_cast<std::uint8_t*>(frame.pixels.data()));
  cv::cvtColor(rgba, impl_->bgr, cv::COLOR_RGBA2BGR);
  impl_->writer.write(impl_->bgr);
  ++impl_->frames;
}

void VideoWriter::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  impl_->writer.release();
  std::error_code ec;
  if (impl_->frames > 0 && !complete(impl_->partial_path, impl_->frames)) {
    std::filesystem::remove(impl_->partial_path, ec);
    throw Error("cannot write video '" + impl_->final_path.string() +
                "': the file is incomplete (disk full or a file size limit?)");
  }
  std::filesystem::rename(impl_->partial_path, impl_->final_path, ec);
  if (ec) {
    std::error_code rm_ec;
    std::filesystem::remove(impl_->partial_path, rm_ec);
    throw Error("cannot write '" + impl_->final_path.string() + "': " + ec.message());
  }
}

int VideoWriter::frames_written() const { return impl_->frames; }

}  // namespace formsim::video
