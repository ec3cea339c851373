// batch::RequestReader and take_reply, the pool's line protocol with its persistent workers:
// the input's bytes arrive in chunks (sized by its first byte), every complete request must
// survive encode_request() and back, and no input may crash either parser.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "batch/worker_protocol.h"
#include "formsim/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace formsim::batch;
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 16;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  RequestReader reader;
  try {
    for (std::size_t at = 0; at < bytes.size(); at += chunk) {
      reader.feed(bytes.data() + at, std::min(chunk, bytes.size() - at));
      while (const std::optional<WorkerRequest> r = reader.next()) {
        RequestReader again;
        const std::string encoded = encode_request(*r);
        again.feed(encoded.data(), encoded.size());
        const std::optional<WorkerRequest> back = again.next();
        if (!back || back->log != r->log || back->args != r->args || again.pending())
          __builtin_trap();
      }
    }
  } catch (const formsim::Error&) {
  }
  std::string answers = bytes;
  try {
    while (const std::optional<WorkerReply> reply = take_reply(answers)) {
      std::string encoded = encode_reply(*reply);
      const std::optional<WorkerReply> back = take_reply(encoded);
      if (!back || back->status != reply->status || back->last != reply->last) __builtin_trap();
    }
  } catch (const formsim::Error&) {
  }
  return 0;
}
