#include "app/plugin_flags.h"

#include <charconv>
#include <filesystem>
#include <set>
#include <system_error>

namespace formsim::app {
namespace {

namespace fs = std::filesystem;

// A YAML double-quoted scalar: any path reads back exactly, whatever its characters.
std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

std::vector<int> parse_ids(const std::string& text, const std::string& flag) {
  std::vector<int> ids;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string part =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    int id = 0;
    const auto [at, ec] = std::from_chars(part.data(), part.data() + part.size(), id);
    if (part.empty() || ec != std::errc() || at != part.data() + part.size() || id < 1)
      throw batch::ArgError(flag + ": '" + part +
                            "' is not a robot id (a whole number >= 1; several: 2,3)");
    ids.push_back(id);
    if (comma == std::string::npos) return ids;
    start = comma + 1;
  }
}

void translate(const std::vector<std::string>& values, const char* name, bool python_ok,
               std::vector<std::string>& out) {
  std::set<int> given;
  const std::string section = std::string(name) + ".robots.";
  for (const std::string& v : values) {
    const std::string flag = std::string("--") + name + " '" + v + "'";
    const std::string usage = python_ok ? " (expected IDS=plugin:LIB.so or IDS=python:FILE.py)"
                                        : " (expected IDS=plugin:LIB.so)";
    const std::size_t eq = v.find('=');
    if (eq == std::string::npos) throw batch::ArgError(flag + ": no '='" + usage);
    const std::vector<int> ids = parse_ids(v.substr(0, eq), flag);
    const std::string rest = v.substr(eq + 1);
    const std::size_t colon = rest.find(':');
    const std::string kind = colon == std::string::npos ? rest : rest.substr(0, colon);
    if (colon == std::string::npos || !(kind == "plugin" || (python_ok && kind == "python")))
      throw batch::ArgError(flag + ": unknown kind '" + kind + "'" + usage);
    const std::string file = rest.substr(colon + 1);
    if (file.empty()) throw batch::ArgError(flag + ": no file after '" + kind + ":'");
    std::error_code ec;
    const fs::path abs = fs::absolute(file, ec).lexically_normal();
    const auto status = fs::status(abs, ec);
    if (!fs::exists(status)) throw batch::ArgError(flag + ": no such file " + abs.string());
    if (!fs::is_regular_file(status))
      throw batch::ArgError(flag + ": " + abs.string() + " is not a regular file");
    for (const int id : ids) {
      if (!given.insert(id).second)
        throw batch::ArgError(flag + ": robot " + std::to_string(id) + " is given a " + name +
                              " twice");
      out.push_back(section + std::to_string(id) + "={" + kind + ": " + yaml_quoted(abs.string()) +
                    "}");
    }
  }
}

}  // namespace

void add_controller_flag(CLI::App* cmd, PluginFlags& f) {
  cmd->add_option("--controller", f.controllers,
                  "Robots IDS (2, or 2,3) run a controller of their own: IDS=plugin:LIB.so (C ABI, "
                  "formsim/plugin.h) or IDS=python:FILE.py (repeatable); the same as "
                  "--set controller.robots.ID={plugin: ABSPATH}")
      ->allow_extra_args(false);
}

void add_plugin_flags(CLI::App* cmd, PluginFlags& f) {
  add_controller_flag(cmd, f);
  cmd->add_option("--detector", f.detectors,
                  "Robots IDS run a marker detector of their own: IDS=plugin:LIB.so (repeatable)")
      ->allow_extra_args(false);
}

std::vector<std::string> plugin_overrides(const PluginFlags& f) {
  std::vector<std::string> out;
  translate(f.controllers, "controller", true, out);
  translate(f.detectors, "detector", false, out);
  return out;
}

}  // namespace formsim::app
