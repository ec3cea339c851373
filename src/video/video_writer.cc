#include "video/video_writer.h"

#include <dlfcn.h>
#include <unistd.h>

#include <mutex>
#include <string>
#include <system_error>

#include "core/diagnostics.h"
#include "core/helper_module.h"
#include "video/videoio_module.h"

namespace formsim::video {

struct VideoWriter::Impl {
  std::filesystem::path final_path;
  std::filesystem::path partial_path;
  int width_px = 0;
  int height_px = 0;
  int frames = 0;
  bool closed = false;
  const FormsimVideoio* io = nullptr;
  void* writer = nullptr;  // io->open's
};

namespace {

// "<stem>.tmp.<pid>.mp4": the temporary naming of io/atomic_file.h (whose stale-file sweep
// removes it after a crash), with the extension last so that FFmpeg picks the MP4 muxer.
std::filesystem::path partial_path_for(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  p.replace_filename(path.stem().string() + ".tmp." + std::to_string(::getpid()) + ".mp4");
  return p;
}

constexpr const char* kModuleFile = "libformsim_videoio.so";

// The video module, opened once per process (and never closed: FFmpeg keeps threads and
// registrations). Throws formsim::Error naming where it looked when it is missing or stale.
const FormsimVideoio& videoio() {
  static std::once_flag once;
  static const FormsimVideoio* api = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    std::vector<std::filesystem::path> searched;
    const auto path = find_helper_module(kModuleFile, "lib/formsim", &searched);
    if (!path) {
      problem = std::string("the video module ") + kModuleFile + " is not installed (searched";
      for (const auto& s : searched) problem.append(" ").append(s.string());
      problem += ")";
      return;
    }
    void* lib = ::dlopen(path->c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
      problem = "cannot load the video module " + path->string() + ": " + ::dlerror();
      return;
    }
    const auto entry = reinterpret_cast<FormsimVideoioEntry>(::dlsym(lib, "formsim_videoio"));
    const FormsimVideoio* got = entry ? entry() : nullptr;
    if (!got || got->abi != kFormsimVideoioAbi) {
      problem = "the video module " + path->string() + " is from another formsim version";
      return;
    }
    api = got;
  });
  if (!api) throw Error(problem);
  return *api;
}

// OpenCV's writer does not report a failed write (a full disk, a file size limit): the file is
// read back and must hold every frame written, else it is incomplete.
bool complete(const FormsimVideoio& io, const std::filesystem::path& path, int frames) {
  return io.count_frames(path.c_str()) == frames;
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
  impl_->io = &videoio();
  impl_->writer = impl_->io->open(impl_->partial_path.c_str(), width_px, height_px, fps);
  if (!impl_->writer) {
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
  if (impl_->io->write_rgba(impl_->writer, frame.pixels.data()) != 0)
    throw Error("cannot write a frame to video '" + impl_->final_path.string() + "'");
  ++impl_->frames;
}

void VideoWriter::close() {
  if (impl_->closed) return;
  impl_->closed = true;
  impl_->io->release(impl_->writer);
  impl_->writer = nullptr;
  std::error_code ec;
  if (impl_->frames > 0 && !complete(*impl_->io, impl_->partial_path, impl_->frames)) {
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
