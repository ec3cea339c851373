// formsim._formsim's data types: Observation (zero-copy image and sensor arrays), Command,
// Blob and the small records. Attribute names drop the unit suffixes of the C++ members; the
// units are those of formsim/observation.h (metres, radians, seconds, pixels).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.h"
#include "formsim/formsim.h"
#include "py_command.h"

namespace py = pybind11;

namespace formsim::python {
namespace {

py::array read_only(py::array a) {
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

// A float64 view of one of `self`'s vectors, kept alive by `self`.
py::object vector_array(const std::vector<double>& v, py::handle self) {
  return read_only(py::array(py::dtype::of<double>(), {py::ssize_t(v.size())},
                             {py::ssize_t{sizeof(double)}}, v.data(), self));
}

std::vector<py::object> blob_list(const std::vector<Blob>& blobs) {
  std::vector<py::object> out;
  out.reserve(blobs.size());
  for (const Blob& b : blobs) out.push_back(py::cast(b));
  return out;
}

}  // namespace

py::object image_array(const ImageView& v, int channels, py::handle holder) {
  if (v.empty()) return py::none();
  py::object base;
  if (v.owner) {
    base = py::capsule(new std::shared_ptr<const void>(v.owner),
                       [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
  } else {
    base = py::reinterpret_borrow<py::object>(holder);
  }
  return read_only(
      py::array(py::dtype::of<std::uint8_t>(),
                {py::ssize_t{v.height_px}, py::ssize_t{v.width_px}, py::ssize_t{channels}},
                {py::ssize_t{v.stride_bytes}, py::ssize_t{4}, py::ssize_t{1}}, v.rgba, base));
}

void bind_types(py::module_& m) {
  py::class_<Blob>(
      m, "Blob", "A marker blob: centroid and area in pixels, bbox [left, right) x [top, bottom).")
      .def(py::init([](int color_id, double cx, double cy, double area,
                       std::tuple<int, int, int, int> bbox) {
             auto [l, t, r, b] = bbox;
             return Blob{color_id, cx, cy, area, l, t, r, b};
           }),
           py::arg("color_id"), py::arg("cx"), py::arg("cy"), py::arg("area") = 0.0,
           py::arg("bbox") = std::tuple<int, int, int, int>{0, 0, 0, 0})
      .def_readwrite("color_id", &Blob::color_id)
      .def_readwrite("cx", &Blob::cx_px)
      .def_readwrite("cy", &Blob::cy_px)
      .def_readwrite("area", &Blob::area_px)
      .def_property_readonly("bbox",
                             [](const Blob& b) {
                               return py::make_tuple(b.left_px, b.top_px, b.right_px, b.bottom_px);
                             })
      .def("__eq__",
           [](const Blob& a, const Blob& b) {
             return a.color_id == b.color_id && a.cx_px == b.cx_px && a.cy_px == b.cy_px &&
                    a.area_px == b.area_px && a.left_px == b.left_px && a.top_px == b.top_px &&
                    a.right_px == b.right_px && a.bottom_px == b.bottom_px;
           })
      .def("__repr__", [](const Blob& b) {
        return "Blob(color_id=" + std::to_string(b.color_id) + ", cx=" + std::to_string(b.cx_px) +
               ", cy=" + std::to_string(b.cy_px) + ", area=" + std::to_string(b.area_px) + ")";
      });

  py::class_<ColorTarget>(
      m, "ColorTarget",
      "A marker to find: robot id and hue in degrees; a two-band marker's "
      "hue_deg is its upper half's, lower_hue_deg its lower half's (else None).")
      .def_readonly("id", &ColorTarget::id)
      .def_readonly("hue_deg", &ColorTarget::hue_deg)
      .def_readonly("lower_hue_deg", &ColorTarget::lower_hue_deg)
      .def("__repr__", [](const ColorTarget& t) {
        std::string s =
            "ColorTarget(id=" + std::to_string(t.id) + ", hue_deg=" + std::to_string(t.hue_deg);
        if (t.lower_hue_deg) s += ", lower_hue_deg=" + std::to_string(*t.lower_hue_deg);
        return s + ")";
      });

  py::class_<CameraIntrinsics>(m, "Intrinsics", "Pinhole model of the delivered frames, pixels.")
      .def_readonly("fx", &CameraIntrinsics::fx_px)
      .def_readonly("fy", &CameraIntrinsics::fy_px)
      .def_readonly("cx", &CameraIntrinsics::cx_px)
      .def_readonly("cy", &CameraIntrinsics::cy_px)
      .def_readonly("width", &CameraIntrinsics::width_px)
      .def_readonly("height", &CameraIntrinsics::height_px);

  py::class_<Pose2>(m, "Pose2", "Planar pose: x, y in metres, yaw in radians.")
      .def_readonly("x", &Pose2::x_m)
      .def_readonly("y", &Pose2::y_m)
      .def_readonly("yaw", &Pose2::yaw_rad)
      .def("__repr__", [](const Pose2& p) {
        return "Pose2(x=" + std::to_string(p.x_m) + ", y=" + std::to_string(p.y_m) +
               ", yaw=" + std::to_string(p.yaw_rad) + ")";
      });

  py::class_<ConductorMessage>(m, "ConductorMessage")
      .def_readonly("from_id", &ConductorMessage::from_id)
      .def_readonly("formation", &ConductorMessage::formation);

  py::class_<ObstacleMessage>(m, "ObstacleMessage",
                              "A robot evades an obstacle (radio.obstacle_broadcast): its id and "
                              "which way it turns (+1 left, -1 right, 0 it only slows).")
      .def_readonly("from_id", &ObstacleMessage::from_id)
      .def_readonly("turn_sign", &ObstacleMessage::turn_sign);

  py::class_<Inbox>(m, "Inbox", "Radio messages delivered at this tick.")
      .def_property_readonly("heartbeats",
                             [](const Inbox& in) {
                               std::vector<int> ids;
                               for (const auto& h : in.heartbeats) ids.push_back(h.from_id);
                               return ids;
                             })
      .def_readonly("conductor", &Inbox::conductor)
      .def_readonly("obstacles", &Inbox::obstacles);

  py::class_<OperatorOrders>(m, "Orders", "An operator's orders heard at this tick (None: none).")
      .def_readonly("switch_to", &OperatorOrders::switch_to)
      .def_readonly("conductor_speed", &OperatorOrders::conductor_speed_m_s);

  py::class_<RobotGeometry>(m, "RobotGeometry",
                            "The robot's own model in its body frame B (metres, radians).")
      .def_readonly("camera_mount_x", &RobotGeometry::camera_mount_x_m)
      .def_readonly("camera_mount_y", &RobotGeometry::camera_mount_y_m)
      .def_readonly("laser_mount_x", &RobotGeometry::laser_mount_x_m)
      .def_readonly("laser_mount_y", &RobotGeometry::laser_mount_y_m)
      .def_readonly("marker_x", &RobotGeometry::marker_x_m)
      .def_readonly("marker_y", &RobotGeometry::marker_y_m)
      .def_readonly("marker_radius", &RobotGeometry::marker_radius_m)
      .def_readonly("chassis_center_x", &RobotGeometry::chassis_center_x_m)
      .def_readonly("chassis_center_y", &RobotGeometry::chassis_center_y_m)
      .def_readonly("chassis_half_length", &RobotGeometry::chassis_half_length_m)
      .def_readonly("chassis_half_width", &RobotGeometry::chassis_half_width_m)
      .def_readonly("sonar_yaw", &RobotGeometry::sonar_yaw_rad);

  py::class_<Observation>(m, "Observation",
                          "What a robot's controller sees at one control tick (observation.h).")
      .def(py::init<>())
      .def_readonly("t", &Observation::t_s)
      .def_readonly("robot_id", &Observation::robot_id)
      .def_readonly("camera_fresh", &Observation::camera_fresh)
      .def_property_readonly("blobs", [](const Observation& o) { return blob_list(o.blobs); })
      .def_readonly("intrinsics", &Observation::camera)
      .def_property_readonly(
          "image",
          [](py::handle self) {
            return image_array(self.cast<const Observation&>().image, 3, self);
          },
          "(H, W, 3) uint8 RGB, a read-only view of the frame (no copy); None before the first "
          "frame")
      .def_property_readonly(
          "image_rgba",
          [](py::handle self) {
            return image_array(self.cast<const Observation&>().image, 4, self);
          },
          "(H, W, 4) uint8 RGBA: the same buffer as image")
      .def_readonly("image_t", &Observation::image_t_s)
      .def_readonly("pan", &Observation::pan_rad)
      .def_property_readonly("laser",
                             [](py::handle self) {
                               return vector_array(self.cast<const Observation&>().laser_ranges_m,
                                                   self);
                             })
      .def_readonly("laser_fov", &Observation::laser_fov_rad)
      .def_readonly("laser_range_max", &Observation::laser_range_max_m)
      .def_property_readonly("sonar",
                             [](py::handle self) {
                               return vector_array(self.cast<const Observation&>().sonar_ranges_m,
                                                   self);
                             })
      .def_readonly("odometry", &Observation::odometry)
      .def_readonly("inbox", &Observation::inbox)
      .def_readonly("orders", &Observation::orders)
      .def_readonly("geometry", &Observation::geometry)
      .def("__repr__", [](const Observation& o) {
        return "Observation(robot_id=" + std::to_string(o.robot_id) +
               ", t=" + std::to_string(o.t_s) + ", blobs=" + std::to_string(o.blobs.size()) + ")";
      });

  py::class_<PyCommand>(m, "Command",
                        "One control tick's command (speeds m/s and rad/s, pan rad), with the "
                        "telemetry a controller may report beside it.")
      .def(py::init([](double tspeed, double rspeed, double pan, std::optional<double> pan_rate,
                       std::vector<int> watch, bool heartbeat,
                       std::optional<std::string> conductor_formation, std::optional<int> friend_id,
                       std::optional<bool> conductor, std::optional<double> camangle) {
             return PyCommand{tspeed,
                              rspeed,
                              pan,
                              pan_rate,
                              std::move(watch),
                              heartbeat,
                              std::move(conductor_formation),
                              friend_id,
                              conductor,
                              camangle};
           }),
           py::arg("tspeed") = 0.0, py::arg("rspeed") = 0.0, py::arg("pan") = 0.0,
           py::arg("pan_rate") = py::none(), py::arg("watch") = std::vector<int>{},
           py::arg("heartbeat") = false, py::arg("conductor_formation") = py::none(),
           py::arg("friend_id") = py::none(), py::arg("conductor") = py::none(),
           py::arg("camangle") = py::none())
      .def_readwrite("tspeed", &PyCommand::tspeed_m_s)
      .def_readwrite("rspeed", &PyCommand::rspeed_rad_s)
      .def_readwrite("pan", &PyCommand::pan_rad)
      .def_readwrite("pan_rate", &PyCommand::pan_rate_rad_s)
      .def_readwrite("watch", &PyCommand::watch)
      .def_readwrite("heartbeat", &PyCommand::heartbeat)
      .def_readwrite("conductor_formation", &PyCommand::conductor_formation)
      .def_readwrite("friend_id", &PyCommand::friend_id)
      .def_readwrite("conductor", &PyCommand::conductor)
      .def_readwrite("camangle", &PyCommand::camangle_rad)
      .def("__repr__", [](const PyCommand& c) {
        return "Command(tspeed=" + std::to_string(c.tspeed_m_s) +
               ", rspeed=" + std::to_string(c.rspeed_rad_s) + ", pan=" + std::to_string(c.pan_rad) +
               ")";
      });

  py::class_<GroundTruth>(m, "GroundTruth",
                          "A robot's true state in the world frame (scoring only).")
      .def_readonly("id", &GroundTruth::id)
      .def_readonly("alive", &GroundTruth::alive)
      .def_property_readonly("x", [](const GroundTruth& g) { return g.pose_W.x_m; })
      .def_property_readonly("y", [](const GroundTruth& g) { return g.pose_W.y_m; })
      .def_property_readonly("yaw", [](const GroundTruth& g) { return g.pose_W.yaw_rad; })
      .def_readonly("pan", &GroundTruth::pan_rad)
      .def_readonly("speed", &GroundTruth::speed_m_s)
      .def_readonly("conductor", &GroundTruth::conductor)
      .def_readonly("friend_id", &GroundTruth::friend_id);

  py::class_<Telemetry>(m, "Telemetry", "What a robot's controller reported about itself.")
      .def_readonly("conductor", &Telemetry::conductor)
      .def_readonly("friend_id", &Telemetry::friend_id)
      .def_readonly("camangle", &Telemetry::camangle_rad)
      .def_readonly("watch_ids", &Telemetry::watch_ids)
      .def_readonly("obstacle_ahead", &Telemetry::obstacle_ahead)
      .def_readonly("aheadbuffer", &Telemetry::aheadbuffer_m)
      .def_readonly("friend_seen", &Telemetry::friend_seen)
      .def_readonly("friend_range", &Telemetry::friend_range_m)
      .def_readonly("friend_bearing", &Telemetry::friend_bearing_rad);
}

}  // namespace formsim::python
