#pragma once
// `formsim run`: its arguments, its command line and the run itself, apart from main.cc so that
// the persistent worker (`formsim worker`, app/worker_server.h) parses and runs exactly what
// `formsim run` does.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "app/plugin_flags.h"
#include "render/renderer.h"

namespace formsim::app {

struct RunArgs {
  std::string world;
  std::string out;
  std::uint64_t seed = 1;
  std::vector<std::string> sets;
  std::string video;
  std::string record;  // --record FILE
  std::string video_layout = "both";
  std::string video_size = "default";
  std::string egl = "auto";
  std::string perception;  // empty: the world's
  bool quiet = false;
  bool no_limits = false;
  bool report = false;  // --report: report.html and figures/ at the end
  PluginFlags plugins;
};

// The `run` subcommand of `app`, its flags writing into `run`.
CLI::App* add_run_command(CLI::App& app, RunArgs& run);

// What a process that runs trial after trial keeps between them.
struct RunHost {
  std::unique_ptr<render::GlContext> gl;  // made by the first run, for its --egl
  std::string gl_platform;                // that --egl
  bool plugins_loaded = false;            // the last run loaded plugins (their code stays loaded)
};

// Runs the trial and writes its outputs: 0, 1 (it failed to run, or its video) or 2 (bad
// input), with the errors on stderr. With a host, its EGL context is reused (and made there
// when it has none).
int run_command(const RunArgs& a, RunHost* host = nullptr);

}  // namespace formsim::app
