#include "batch/worker_protocol.h"

#include <sys/socket.h>

#include <cerrno>
#include <charconv>

#include "core/diagnostics.h"

namespace formsim::batch {
namespace {

void append_escaped(std::string& out, const std::string& text) {
  for (const char c : text) {
    if (c == '\\')
      out += "\\\\";
    else if (c == '\n')
      out += "\\n";
    else
      out += c;
  }
}

std::string unescape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\' || i + 1 == text.size()) {
      out += text[i];
      continue;
    }
    const char next = text[++i];
    out += next == 'n' ? '\n' : next;
  }
  return out;
}

std::string shown(std::string_view line) {
  std::string s(line.substr(0, 80));
  if (line.size() > 80) s += "...";
  return "'" + s + "'";
}

}  // namespace

std::string encode_request(const WorkerRequest& r) {
  std::string out = "log ";
  append_escaped(out, r.log);
  out += '\n';
  for (const auto& a : r.args) {
    out += "arg ";
    append_escaped(out, a);
    out += '\n';
  }
  out += "end\n";
  return out;
}

std::optional<WorkerRequest> RequestReader::next() {
  WorkerRequest r;
  bool have_log = false;
  std::size_t at = 0;
  for (;;) {
    const std::size_t eol = buffer_.find('\n', at);
    if (eol == std::string::npos) return std::nullopt;
    const std::string_view line(buffer_.data() + at, eol - at);
    at = eol + 1;
    if (line == "end") {
      if (!have_log) throw Error("worker request without a log line");
      buffer_.erase(0, at);
      return r;
    }
    if (line.starts_with("log ")) {
      r.log = unescape(line.substr(4));
      have_log = true;
    } else if (line.starts_with("arg ")) {
      r.args.push_back(unescape(line.substr(4)));
    } else {
      throw Error("bad worker request line " + shown(line));
    }
  }
}

std::string encode_reply(const WorkerReply& r) {
  return "done " + std::to_string(r.status) + (r.last ? " last\n" : "\n");
}

std::optional<WorkerReply> take_reply(std::string& buffer) {
  const std::size_t eol = buffer.find('\n');
  if (eol == std::string::npos) return std::nullopt;
  std::string_view line(buffer.data(), eol);
  WorkerReply r;
  if (line.ends_with(" last")) {
    r.last = true;
    line.remove_suffix(5);
  }
  const char* end = line.data() + line.size();
  if (!line.starts_with("done ")) throw Error("bad worker reply " + shown(buffer.substr(0, eol)));
  const auto [p, ec] = std::from_chars(line.data() + 5, end, r.status);
  if (ec != std::errc() || p != end)
    throw Error("bad worker reply " + shown(buffer.substr(0, eol)));
  buffer.erase(0, eol + 1);
  return r;
}

bool send_all(int fd, std::string_view bytes) {
  for (std::size_t sent = 0; sent < bytes.size();) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace formsim::batch
