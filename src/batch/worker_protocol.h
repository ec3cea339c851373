#pragma once
// What the pool and a persistent worker say to each other over the worker's socket (fd 3 of the
// worker): the pool sends a run, the worker runs it and answers with its exit status, then waits
// for the next one. Line-based, so that a shell script can serve it in the tests:
//
//   log PATH      the run's stdout and stderr go to this file (created or truncated)
//   arg TEXT      the run's argv, one line per argument, in order (argv[0] not included)
//   end           the request is complete
//   done STATUS   the worker's answer: the run's exit status (what `formsim run` would return)
//   done STATUS last   the same, and the worker exits now rather than take another run
//
// PATH and TEXT escape '\\' as "\\\\" and a line break as "\\n"; nothing else is escaped.
// A worker that reaches the end of its socket exits with status 0.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace formsim::batch {

// The file descriptor a persistent worker holds its socket on.
inline constexpr int kWorkerSocketFd = 3;

struct WorkerRequest {
  std::string log;                // the run's stdout and stderr
  std::vector<std::string> args;  // the run's argv without argv[0]
};

std::string encode_request(const WorkerRequest& r);

// Accumulates the bytes a worker reads and hands out each complete request.
class RequestReader {
 public:
  void feed(const char* data, std::size_t size) { buffer_.append(data, size); }
  // The next complete request, nullopt when there is none yet. Throws formsim::Error on a line
  // that is none of the above.
  std::optional<WorkerRequest> next();
  // Bytes received that are not a complete request yet.
  bool pending() const { return !buffer_.empty(); }

 private:
  std::string buffer_;
};

struct WorkerReply {
  int status = 0;
  bool last = false;  // the worker exits after it
};

std::string encode_reply(const WorkerReply& r);
// The reply at the start of `buffer`, erased from it; nullopt while its line is incomplete.
// Throws formsim::Error on any other line.
std::optional<WorkerReply> take_reply(std::string& buffer);

// Writes all of `bytes` to the socket `fd` (MSG_NOSIGNAL: a peer that has gone is an error, not
// a SIGPIPE). False when the peer has gone or the socket failed.
bool send_all(int fd, std::string_view bytes);

}  // namespace formsim::batch
