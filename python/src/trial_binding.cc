// formsim._formsim's trial: formsim::Trial for Python (formsim/trial.py wraps it), with Python
// controllers and detectors as C++ ones. They are called from inside Trial.step on the caller's
// thread, the GIL held.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "formsim/formsim.h"
#include "py_command.h"

namespace py = pybind11;

namespace formsim::python {
namespace {

// A controller written in Python: any object with step(obs) -> formsim.Command.
class PyController final : public Controller {
 public:
  PyController(int robot_id, py::object obj)
      : robot_id_(robot_id), obj_(std::move(obj)), step_(obj_.attr("step")) {}

  Command step(const Observation& obs, Telemetry& telemetry) override {
    try {
      py::object r = step_(obs);
      if (!py::isinstance<PyCommand>(r))
        throw Error("robot " + std::to_string(robot_id_) +
                    ": step() must return a formsim.Command, not " +
                    py::str(py::type::handle_of(r).attr("__name__")).cast<std::string>());
      const auto& c = r.cast<const PyCommand&>();
      to_telemetry(c, telemetry);
      return to_command(c, robot_id_);
    } catch (const py::error_already_set& e) {
      throw Error("robot " + std::to_string(robot_id_) + " Python controller: " + describe(e));
    }
  }

  // The object's optional initial_telemetry() -> formsim.Command (its watch and telemetry).
  Telemetry initial_telemetry() const override {
    Telemetry t;
    try {
      if (!py::hasattr(obj_, "initial_telemetry")) return t;
      py::object r = obj_.attr("initial_telemetry")();
      if (!py::isinstance<PyCommand>(r))
        throw Error("robot " + std::to_string(robot_id_) +
                    ": initial_telemetry() must return a formsim.Command");
      to_telemetry(r.cast<const PyCommand&>(), t);
    } catch (const py::error_already_set& e) {
      throw Error("robot " + std::to_string(robot_id_) + " Python controller: " + describe(e));
    }
    return t;
  }

 private:
  int robot_id_;
  py::object obj_;
  py::object step_;  // the bound method, looked up once
};

// A detector written in Python: detect(image, targets) -> list of formsim.Blob, the image the
// (H, W, 3) view of the delivered frame.
class PyDetector final : public Detector {
 public:
  PyDetector(int robot_id, py::object obj)
      : robot_id_(robot_id), obj_(std::move(obj)), detect_(obj_.attr("detect")) {}

  void detect(const ImageView& image, const std::vector<ColorTarget>& targets,
              std::vector<Blob>& out) override {
    try {
      // Without an owner the pixels live for this call only; a capsule stands in as the base
      // (a base is what keeps NumPy from copying them).
      py::object view = py::none();
      if (!image.empty())
        view =
            image_array(image, 3, py::capsule(static_cast<const void*>(image.rgba), [](void*) {}));
      py::object r = detect_(view, targets);
      for (py::handle b : r) out.push_back(b.cast<Blob>());
    } catch (const py::error_already_set& e) {
      throw Error("robot " + std::to_string(robot_id_) + " Python detector: " + describe(e));
    } catch (const py::cast_error&) {
      throw Error("robot " + std::to_string(robot_id_) +
                  " Python detector: detect() must return a list of formsim.Blob");
    }
  }

 private:
  int robot_id_;
  py::object obj_;
  py::object detect_;
};

std::map<int, Command> to_commands(const std::map<int, PyCommand>& commands) {
  std::map<int, Command> out;
  for (const auto& [id, c] : commands) out.emplace(id, to_command(c, id));
  return out;
}

}  // namespace

void bind_trial(py::module_& m) {
  // The C++ Trial; formsim.Trial (trial.py) adds the Pythonic surface over it.
  py::class_<Trial>(m, "_Trial")
      .def(py::init([](const std::filesystem::path& world, std::uint64_t seed,
                       std::vector<std::string> overrides,
                       std::optional<std::filesystem::path> video, std::string egl) {
             return std::make_unique<Trial>(
                 world, TrialOptions{seed, std::move(overrides), std::move(video), std::move(egl)});
           }),
           py::arg("world"), py::arg("seed"), py::arg("overrides"), py::arg("video"),
           py::arg("egl"))
      .def("observations",
           [](Trial& t) {
             py::dict out;
             for (const auto& [id, obs] : t.observations()) out[py::int_(id)] = obs;  // copies
             return out;
           })
      .def("step", [](Trial& t, const std::map<int, PyCommand>& c) { t.step(to_commands(c)); })
      .def_property_readonly("done", &Trial::done)
      .def_property_readonly("failed", &Trial::failed)
      .def_property_readonly("time", &Trial::time_s)
      .def_property_readonly("robot_ids", &Trial::robot_ids)
      .def("set_controller",
           [](Trial& t, int id, py::object obj) {
             t.set_controller(id, std::make_unique<PyController>(id, std::move(obj)));
           })
      .def("set_detector",
           [](Trial& t, int id, py::object obj) {
             t.set_detector(id, std::make_unique<PyDetector>(id, std::move(obj)));
           })
      .def("telemetry", &Trial::telemetry, py::return_value_policy::copy)
      .def("ground_truth", &Trial::ground_truth)
      .def("summary_json", &Trial::summary_json)
      .def("write_outputs", &Trial::write_outputs);
}

}  // namespace formsim::python
