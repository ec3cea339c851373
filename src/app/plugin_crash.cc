#include "app/plugin_crash.h"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <nlohmann/json.hpp>

#include "plugin/active_call.h"

namespace formsim::app {
namespace {

constexpr const char* kPlaceholder = "@FORMSIM_CRASH_REASON@";

// Filled by install_plugin_crash_handler, read only by the handler.
struct CrashTemplate {
  std::string json_head, json_tail;  // summary.json around the escaped reason
  std::string tmp_path, final_path;
};
CrashTemplate* g_template = nullptr;
// Set once the run's own summary.json is written: a crash after that (in exit handlers, or the
// sanitizers' exit-time checks) must not replace it.
volatile sig_atomic_t g_summary_written = 0;

// Async-signal-safe output: a fixed buffer and write(2).
struct Out {
  char buf[8192];
  std::size_t n = 0;
  void add(const char* s, std::size_t len) {
    for (std::size_t i = 0; i < len && n < sizeof buf; ++i) buf[n++] = s[i];
  }
  void add(const char* s) { add(s, std::strlen(s)); }
  void add_int(int v) {
    char digits[16];
    int k = 0;
    unsigned u = v < 0 ? 0u - static_cast<unsigned>(v) : static_cast<unsigned>(v);
    do digits[k++] = static_cast<char>('0' + u % 10);
    while ((u /= 10) && k < 15);
    if (v < 0) add("-");
    while (k) add(&digits[--k], 1);
  }
  // As a JSON string's contents: quotes, backslashes and control bytes escaped.
  void add_json(const char* s) {
    static const char hex[] = "0123456789abcdef";
    for (; *s; ++s) {
      const auto c = static_cast<unsigned char>(*s);
      if (c == '"' || c == '\\') {
        const char e[2] = {'\\', static_cast<char>(c)};
        add(e, 2);
      } else if (c < 0x20) {
        const char e[6] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 15]};
        add(e, 6);
      } else {
        add(s, 1);
      }
    }
  }
  void write_to(int fd) const {
    std::size_t done = 0;
    while (done < n) {
      const ssize_t w = ::write(fd, buf + done, n - done);
      if (w <= 0) return;
      done += static_cast<std::size_t>(w);
    }
  }
};

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGABRT:
      return "SIGABRT";
    default:
      return "signal";
  }
}

// The reason, e.g. "controller plugin /p/libx.so (robot 2) crashed: signal 11 (SIGSEGV)".
void add_reason(Out& o, int sig, bool json) {
  const char* who = plugin::active_plugin_call();
  const char* whom = who ? who : "formsim (outside any plugin call; plugins were loaded)";
  json ? o.add_json(whom) : o.add(whom);
  o.add(" crashed: signal ");
  o.add_int(sig);
  o.add(" (");
  o.add(signal_name(sig));
  o.add(")");
}

void on_fatal_signal(int sig) {
  const CrashTemplate* t = g_template;
  if (t && !g_summary_written) {
    Out json;
    json.add(t->json_head.data(), t->json_head.size());
    add_reason(json, sig, true);
    json.add(t->json_tail.data(), t->json_tail.size());
    const int fd = ::open(t->tmp_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      json.write_to(fd);
      ::close(fd);
      ::rename(t->tmp_path.c_str(), t->final_path.c_str());
    }
  }
  Out line;
  line.add("formsim: error: ");
  add_reason(line, sig, false);
  line.add("\n");
  line.write_to(STDERR_FILENO);
  ::_exit(1);
}

}  // namespace

std::string crash_summary_json(const std::string& world, std::uint64_t seed,
                               const std::string& reason) {
  // The keys a battery needs of a summary (batch/summary_reader.h), the figures unknown.
  nlohmann::ordered_json j;
  j["world"] = world;
  j["seed"] = seed;
  j["sim_seconds"] = nullptr;
  j["wall_seconds"] = nullptr;
  j["ft2_m"] = nlohmann::json::array();
  j["pct_in_formation_after_ft2"] = nullptr;
  j["success"] = false;
  j["failure_reason"] = reason;
  j["crashed"] = true;
  return j.dump(2) + "\n";
}

void install_plugin_crash_handler(const std::filesystem::path& out_dir, const std::string& world,
                                  std::uint64_t seed) {
  // Never freed: the handler may run during exit, after static objects are destroyed.
  static CrashTemplate& t = *new CrashTemplate;
  const std::string text = crash_summary_json(world, seed, kPlaceholder);
  const std::size_t at = text.find(kPlaceholder);
  t.json_head = text.substr(0, at);
  t.json_tail = text.substr(at + std::strlen(kPlaceholder));
  t.final_path = (out_dir / "summary.json").string();
  t.tmp_path = t.final_path + ".tmp." + std::to_string(::getpid());
  g_summary_written = 0;
  g_template = &t;

  // Its own stack: a plugin that overflows its stack leaves none for the handler.
  static char alt_stack[64 * 1024];
  stack_t ss{};
  ss.ss_sp = alt_stack;
  ss.ss_size = sizeof alt_stack;
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_fatal_signal;
  sa.sa_flags = SA_ONSTACK | SA_RESETHAND;  // a second fault in the handler kills as usual
  sigemptyset(&sa.sa_mask);
  for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(sig, &sa, nullptr);
}

void keep_written_summary() { g_summary_written = 1; }

}  // namespace formsim::app
