#include "io/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <system_error>
#include <utility>

#include "core/diagnostics.h"

namespace formsim::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, int err) {
  throw Error("cannot write '" + path.string() + "': " + std::strerror(err));
}

// The pid in a temporary's name ("x.tmp.123" or "x.tmp.123.mp4"), else nullopt.
std::optional<pid_t> temp_owner(const std::string& name) {
  std::string_view s = name;
  if (s.size() > 4 && s.substr(s.size() - 4) == ".mp4") s.remove_suffix(4);
  const std::size_t at = s.rfind(".tmp.");
  if (at == std::string_view::npos || at == 0) return std::nullopt;
  const std::string_view digits = s.substr(at + 5);
  long long pid = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || pid <= 0 ||
      pid > 0x7fffffff)
    return std::nullopt;
  return static_cast<pid_t>(pid);
}

}  // namespace

int remove_stale_temp_files(const std::filesystem::path& dir) {
  std::error_code ec;
  int removed = 0;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const auto pid = temp_owner(it->path().filename().string());
    if (!pid || *pid == ::getpid()) continue;
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    // EPERM: the process exists but is someone else's.
    if (::kill(*pid, 0) == 0 || errno != ESRCH) continue;
    std::error_code rm_ec;
    if (std::filesystem::remove(it->path(), rm_ec)) ++removed;
  }
  return removed;
}

void prepare_output_dir(const std::filesystem::path& dir) {
  const std::string head = "cannot use '" + dir.string() + "' as the output directory: ";
  if (dir.empty()) throw Error(head + "the path is empty");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(head + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) throw Error(head + "it is not a directory");
  // Can files be created there (a read-only or pseudo file system such as /proc cannot)?
  const std::filesystem::path probe = dir / (".formsim-probe.tmp." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(head + "cannot create files there: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
  remove_stale_temp_files(dir);
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path path)
    : path_(std::move(path)), tmp_(path_.string() + ".tmp." + std::to_string(::getpid())) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, errno);
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ < 0) return;
  ::close(fd_);
  ::unlink(tmp_.c_str());
}

void AtomicFileWriter::append(std::string_view bytes) {
  if (fd_ < 0) throw Error("cannot write '" + path_.string() + "': already committed");
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(path_, errno);  // the destructor removes the temporary
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void AtomicFileWriter::commit() {
  if (fd_ < 0) throw Error("cannot write '" + path_.string() + "': already committed");
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, err);
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp_.c_str());
    fail(path_, err);
  }
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  AtomicFileWriter out(path);
  out.append(content);
  out.commit();
}

}  // namespace formsim::io
