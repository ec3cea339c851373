#pragma once
// Outputs are written to a temporary file beside the target and renamed into place, so a reader
// never sees a half-written file and an interrupted run leaves the previous file intact. A
// temporary is named after its target and the writer's pid: "<name>.tmp.<pid>" (a video keeps
// its extension last, "<stem>.tmp.<pid>.mp4", for the muxer; video/video_writer.cc). A run
// killed mid-write leaves its temporaries behind; the next run into the same directory removes
// those whose pid no longer lives (remove_stale_temp_files).
#include <filesystem>
#include <string_view>

namespace formsim::io {

// A file written piece by piece into its temporary and renamed onto `path` by commit(); until
// then `path` is untouched, and a writer destroyed without commit() removes its temporary.
// Every method throws formsim::Error with the path and errno text on failure.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::filesystem::path path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void append(std::string_view bytes);
  void commit();

 private:
  std::filesystem::path path_;
  std::string tmp_;
  int fd_ = -1;
};

// Throws formsim::Error with the path and errno text on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Removes the regular files of `dir` named as temporaries of a process that no longer exists
// (not this process, not a live one; a pid of another pid namespace may look dead: do not share
// an output directory between containers). Returns how many were removed; errors are ignored.
int remove_stale_temp_files(const std::filesystem::path& dir);

// Makes `dir` a usable output directory before any work is done: creates it (and its parents),
// checks that it is a directory this process can create files in, and removes stale
// temporaries. Throws formsim::Error ("cannot use 'DIR' as the output directory: ...").
void prepare_output_dir(const std::filesystem::path& dir);

}  // namespace formsim::io
