// libformsim_python_bridge.so: a controller plugin (formsim/plugin.h) that runs a Python class.
// `formsim run --controller ID=python:FILE.py` loads it with the params file=FILE (absolute),
// then the user's; `class` picks the class, the rest go to its __init__ (formsim/_plugin.py).
//
// It embeds Python when the process has none (the command line) and reuses the running
// interpreter otherwise (a formsim.Trial inside Python). The observation's image is a view of
// the loader's frame, valid during step() only (no owner crosses the C ABI): a controller that
// keeps a frame past step() must copy it.
#include <dlfcn.h>
#include <pybind11/embed.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "formsim/observation.h"
#include "formsim/plugin.h"
#include "py_command.h"

namespace py = pybind11;

#define FORMSIM_EXPORT extern "C" __attribute__((visibility("default")))

namespace {

void write_error(char* error, size_t size, const std::string& msg) {
  if (error == nullptr || size == 0) return;
  std::snprintf(error, size, "%s", msg.c_str());
}

// Holds the GIL for a scope; re-entrant, so it also serves a trial stepped from Python.
class Gil {
 public:
  Gil() : state_(PyGILState_Ensure()) {}
  ~Gil() { PyGILState_Release(state_); }
  Gil(const Gil&) = delete;
  Gil& operator=(const Gil&) = delete;

 private:
  PyGILState_STATE state_;
};

void ensure_interpreter() {
  if (Py_IsInitialized()) return;
  // No signal handlers: SIGINT and SIGTERM stay the worker's (a battery stops its workers so).
  py::initialize_interpreter(false);
  // The interpreter stays for the process (NumPy cannot be initialised twice); each call below
  // takes the GIL.
  PyEval_SaveThread();
}

// The package's parent folder: the bridge lives in <parent>/formsim/.
std::string package_parent_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&formsim_controller_create), &info) == 0 ||
      info.dli_fname == nullptr)
    throw std::runtime_error("cannot locate the bridge library (dladdr failed)");
  return std::filesystem::absolute(info.dli_fname).parent_path().parent_path().string();
}

struct PyPlugin {
  int robot_id = 0;
  py::object instance;
  py::object step;   // the bound method, looked up once
  py::object flush;  // formsim._plugin.flush_output
  // What the class's optional initial_telemetry() returned, asked at create() where an error
  // can still be reported.
  std::optional<formsim_command> initial;
};

formsim::Observation from_c(const formsim_observation& o) {
  formsim::Observation obs;
  obs.t_s = o.t_s;
  obs.robot_id = o.robot_id;
  obs.camera_fresh = o.camera_fresh != 0;
  obs.blobs.reserve(static_cast<size_t>(std::max(o.n_blobs, 0)));
  for (int32_t i = 0; i < o.n_blobs; ++i) {
    const formsim_blob& b = o.blobs[i];
    obs.blobs.push_back(
        {b.color_id, b.cx_px, b.cy_px, b.area_px, b.left_px, b.top_px, b.right_px, b.bottom_px});
  }
  obs.camera.fx_px = o.fx_px;
  obs.camera.fy_px = o.fy_px;
  obs.camera.cx_px = o.cx_px;
  obs.camera.cy_px = o.cy_px;
  obs.camera.width_px = o.camera_width_px;
  obs.camera.height_px = o.camera_height_px;
  obs.image = {o.image.rgba, o.image.width_px, o.image.height_px, o.image.stride_bytes, nullptr};
  obs.image_t_s = o.image_t_s;
  obs.pan_rad = o.pan_rad;
  if (o.n_laser > 0) obs.laser_ranges_m.assign(o.laser_ranges_m, o.laser_ranges_m + o.n_laser);
  obs.laser_fov_rad = o.laser_fov_rad;
  obs.laser_range_max_m = o.laser_range_max_m;
  if (o.n_sonar > 0) obs.sonar_ranges_m.assign(o.sonar_ranges_m, o.sonar_ranges_m + o.n_sonar);
  obs.odometry = {o.odometry_x_m, o.odometry_y_m, o.odometry_yaw_rad};
  for (int32_t i = 0; i < o.n_heartbeats; ++i) obs.inbox.heartbeats.push_back({o.heartbeat_ids[i]});
  for (int32_t i = 0; i < o.n_conductor; ++i)
    obs.inbox.conductor.push_back({o.conductor_ids[i], o.conductor_formations[i]});
  if (o.order_switch_to != nullptr) obs.orders.switch_to = o.order_switch_to;
  if (o.has_order_speed != 0) obs.orders.conductor_speed_m_s = o.order_speed_m_s;
  formsim::RobotGeometry& g = obs.geometry;
  g.camera_mount_x_m = o.camera_mount_x_m;
  g.camera_mount_y_m = o.camera_mount_y_m;
  g.laser_mount_x_m = o.laser_mount_x_m;
  g.laser_mount_y_m = o.laser_mount_y_m;
  g.marker_x_m = o.marker_x_m;
  g.marker_y_m = o.marker_y_m;
  g.marker_radius_m = o.marker_radius_m;
  g.chassis_center_x_m = o.chassis_center_x_m;
  g.chassis_center_y_m = o.chassis_center_y_m;
  g.chassis_half_length_m = o.chassis_half_length_m;
  g.chassis_half_width_m = o.chassis_half_width_m;
  if (o.sonar_yaw_rad != nullptr && o.n_sonar > 0)
    g.sonar_yaw_rad.assign(o.sonar_yaw_rad, o.sonar_yaw_rad + o.n_sonar);
  return obs;
}

// Returns an error message, empty when the command fits the C struct.
std::string to_c(const formsim::python::PyCommand& c, formsim_command& out) {
  if (c.watch.size() > FORMSIM_MAX_WATCH_IDS)
    return "watch names " + std::to_string(c.watch.size()) + " ids, at most " +
           std::to_string(FORMSIM_MAX_WATCH_IDS) + " fit";
  if (c.conductor_formation && c.conductor_formation->size() >= FORMSIM_MAX_FORMATION_NAME)
    return "conductor_formation is longer than " + std::to_string(FORMSIM_MAX_FORMATION_NAME - 1) +
           " characters";
  out.tspeed_m_s = c.tspeed_m_s;
  out.rspeed_rad_s = c.rspeed_rad_s;
  out.pan_target_rad = c.pan_rad;
  out.pan_velocity_mode = c.pan_rate_rad_s.has_value() ? 1 : 0;
  out.pan_rate_rad_s = c.pan_rate_rad_s.value_or(0.0);
  std::copy(c.watch.begin(), c.watch.end(), out.watch_ids);
  out.n_watch_ids = static_cast<int32_t>(c.watch.size());
  out.send_heartbeat = c.heartbeat ? 1 : 0;
  out.send_conductor = c.conductor_formation.has_value() ? 1 : 0;
  if (c.conductor_formation)
    std::memcpy(out.conductor_formation, c.conductor_formation->c_str(),
                c.conductor_formation->size() + 1);
  out.conductor = c.conductor.value_or(c.conductor_formation.has_value()) ? 1 : 0;
  if (c.friend_id) out.friend_id = *c.friend_id;
  if (c.camangle_rad) out.camangle_rad = *c.camangle_rad;
  return {};
}

}  // namespace

FORMSIM_EXPORT uint32_t formsim_plugin_abi_version(void) { return FORMSIM_PLUGIN_ABI_VERSION; }

FORMSIM_EXPORT void* formsim_controller_create(int32_t robot_id, const formsim_param* params,
                                               int32_t n_params, char* error, size_t error_size) {
  try {
    ensure_interpreter();
    Gil gil;
    try {
      std::string file;
      py::object class_name = py::none();
      py::list rest;
      for (int32_t i = 0; i < n_params; ++i) {
        const std::string key = params[i].key, value = params[i].value;
        if (key == "file")
          file = value;
        else if (key == "class")
          class_name = py::str(value);
        else
          rest.append(py::make_tuple(key, value));
      }
      if (file.empty()) {
        write_error(error, error_size,
                    "the Python bridge needs the param file=<path of a .py file>");
        return nullptr;
      }
      py::list sys_path = py::module_::import("sys").attr("path");
      const py::str parent(package_parent_dir());
      if (!sys_path.contains(parent)) sys_path.insert(0, parent);
      py::module_ loader = py::module_::import("formsim._plugin");
      auto plugin = std::make_unique<PyPlugin>();
      plugin->robot_id = robot_id;
      plugin->instance = loader.attr("load_controller")(file, robot_id, rest, class_name);
      plugin->step = plugin->instance.attr("step");
      plugin->flush = loader.attr("flush_output");
      if (py::hasattr(plugin->instance, "initial_telemetry")) {
        py::object r = plugin->instance.attr("initial_telemetry")();
        std::string problem = "initial_telemetry() must return a formsim.Command";
        if (py::isinstance<formsim::python::PyCommand>(r)) {
          formsim_command c{};
          c.friend_id = -1;
          problem = to_c(r.cast<const formsim::python::PyCommand&>(), c);
          if (problem.empty()) plugin->initial = c;
        }
        if (!problem.empty()) {
          write_error(error, error_size, problem);
          return nullptr;
        }
      }
      return plugin.release();
    } catch (const py::error_already_set& e) {
      write_error(error, error_size, formsim::python::describe(e));
      return nullptr;
    }
  } catch (const std::exception& e) {
    write_error(error, error_size, e.what());
    return nullptr;
  }
}

FORMSIM_EXPORT int32_t formsim_controller_step(void* controller,
                                               const formsim_observation* observation,
                                               formsim_command* command, char* error,
                                               size_t error_size) {
  auto* plugin = static_cast<PyPlugin*>(controller);
  Gil gil;
  try {
    py::object r = plugin->step(py::cast(from_c(*observation), py::return_value_policy::move));
    if (!py::isinstance<formsim::python::PyCommand>(r)) {
      write_error(error, error_size,
                  "step() must return a formsim.Command, not " +
                      py::str(py::type::handle_of(r).attr("__name__")).cast<std::string>());
      return 1;
    }
    const std::string problem = to_c(r.cast<const formsim::python::PyCommand&>(), *command);
    if (!problem.empty()) {
      write_error(error, error_size, problem);
      return 1;
    }
    return 0;
  } catch (const py::error_already_set& e) {
    write_error(error, error_size, formsim::python::describe(e));
  } catch (const std::exception& e) {
    write_error(error, error_size, e.what());
  }
  return 1;
}

FORMSIM_EXPORT void formsim_controller_initial_telemetry(void* controller,
                                                         formsim_command* telemetry) {
  const auto* plugin = static_cast<const PyPlugin*>(controller);
  if (plugin->initial) *telemetry = *plugin->initial;
}

FORMSIM_EXPORT void formsim_controller_destroy(void* controller) {
  auto* plugin = static_cast<PyPlugin*>(controller);
  if (plugin == nullptr) return;
  Gil gil;
  try {
    // The interpreter is never finalised, so what the class printed is flushed here.
    plugin->flush();
  } catch (const py::error_already_set&) {
    // A closed stdout is no reason to fail the trial at its end.
  }
  delete plugin;
}
