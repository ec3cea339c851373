// `controller.robots` and `detector.robots`: which robots run a user's plugin instead of the
// built-in controller or detector (model::PluginRef). Only the files are checked here; loading
// them (ABI, symbols) is plugin::PluginSet's, before the trial starts.
#include <system_error>

#include "io/world_reader.h"

namespace formsim::io::detail {

void WorldReader::plugins(const MapView& section, bool python_ok,
                          std::map<int, model::PluginRef>& out) {
  const Node* robots = section.get("robots");
  if (!robots) return;
  const std::string robots_path = section.path_of("robots");
  if (!robots->is_map()) {
    d.error(robots->loc, "expected a map of robot ids for " + yaml::quote(robots_path) + ", got " +
                             yaml::describe(*robots));
    return;
  }
  const std::string schema_path = robots_path + ".<id>";
  for (const auto& [key, value] : robots->entries) {
    const auto id = yaml::parse_integer(key.text);
    if (!id || *id < 1 || !key.plain) {
      d.error(key.loc, "expected a robot id in " + yaml::quote(robots_path) + ", got " +
                           yaml::describe(key));
      continue;
    }
    const bool known =
        robot_ids.count(static_cast<int>(*id)) || added_ids.count(static_cast<int>(*id));
    if (robots_ok && !known) {
      std::string ids;
      for (const auto& [k, at] : robot_ids) ids += (ids.empty() ? "" : ", ") + std::to_string(k);
      for (int k : added_ids) ids += ", " + std::to_string(k);
      d.error(key.loc, "no robot " + key.text + " in this world for " + yaml::quote(robots_path) +
                           " (robot ids: " + ids + ")");
    }
    const std::string path = yaml::join_path(robots_path, key.text);
    const MapView r(value, path, keys_at(schema_path), d);
    if (!r.valid()) continue;

    model::PluginRef ref;
    const int given = int(r.has("plugin")) + int(python_ok && r.has("python"));
    if (given != 1) {
      d.error(r.loc(), given ? yaml::quote(path) + " takes either 'plugin' or 'python', not both"
                       : python_ok ? yaml::quote(path) +
                                         " needs 'plugin' (a shared library) or 'python' "
                                         "(a Python file)"
                                   : yaml::quote(path) + " needs 'plugin' (a shared library)");
      continue;
    }
    const std::string_view file_key = r.has("plugin") ? "plugin" : "python";
    ref.kind = file_key == "plugin" ? model::PluginRef::Kind::shared_library
                                    : model::PluginRef::Kind::python;
    ref.where = r.loc_of(file_key);
    std::string file;
    bool ok = r.string(file_key, file);
    if (ok && file.empty()) {
      d.error(ref.where, yaml::quote(r.path_of(file_key)) + " must not be empty");
      ok = false;
    }
    if (ok) {
      const std::filesystem::path resolved = resolve(file);
      std::error_code ec;
      const auto status = std::filesystem::status(resolved, ec);
      const std::string what = ref.kind == model::PluginRef::Kind::python ? "python" : "plugin";
      if (!std::filesystem::exists(status)) {
        d.error(ref.where,
                what + " file '" + file + "' not found (resolved to '" + resolved.string() + "')");
        ok = false;
      } else if (!std::filesystem::is_regular_file(status)) {
        d.error(ref.where, what + " file '" + file + "' is not a regular file (resolved to '" +
                               resolved.string() + "')");
        ok = false;
      } else {
        ref.path = std::filesystem::absolute(resolved, ec).lexically_normal();
      }
    }

    if (const Node* params = r.get("params")) {
      const std::string params_path = r.path_of("params");
      if (!params->is_map()) {
        d.error(params->loc, "expected a map for " + yaml::quote(params_path) + ", got " +
                                 yaml::describe(*params));
        ok = false;
      } else {
        for (const auto& [k, v] : params->entries) {
          // Plugins get strings: a nested map or list has no one string to be.
          if (!v.is_scalar()) {
            d.error(v.loc, yaml::quote(yaml::join_path(params_path, k.text)) +
                               " must be a scalar (a plugin parameter is a string), got " +
                               yaml::describe(v));
            ok = false;
            continue;
          }
          ref.params.emplace_back(k.text, v.text);
        }
      }
    }
    if (ok) out[static_cast<int>(*id)] = std::move(ref);
  }
}

}  // namespace formsim::io::detail
