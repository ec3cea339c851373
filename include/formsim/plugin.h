/* formsim's plugin ABI: a controller or a detector in a shared library, loaded with dlopen.
 * Plain C, so that a plugin built by another compiler or in another language works. A plugin
 * exports formsim_plugin_abi_version() and the functions of what it provides (a controller, a
 * detector, or both); formsim checks the version and every symbol before the trial starts.
 *
 * Lifetime: create() once per robot that names the plugin, step()/detect() once per control tick
 * (per delivered frame), destroy() at the end. Every pointer handed to the plugin is valid for
 * that call only. Units and frames are those of formsim/observation.h: metres, radians (CCW
 * positive), seconds of simulated time; pixels x right, y down from the top-left corner.
 *
 * Errors: create() returns NULL, step()/detect() return non-zero, after writing a message to
 * `error` (at most error_size bytes, NUL-terminated); the trial then fails with that message.
 * A C++ plugin must not let an exception leave these functions. */
#ifndef FORMSIM_PLUGIN_H
#define FORMSIM_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct or signature below changes. */
#define FORMSIM_PLUGIN_ABI_VERSION 1u

typedef struct formsim_param {
  const char* key;
  const char* value;
} formsim_param;

/* RGBA8, rows of stride_bytes, row 0 the top of the picture. */
typedef struct formsim_image_view {
  const uint8_t* rgba;
  int32_t width_px;
  int32_t height_px;
  int32_t stride_bytes;
} formsim_image_view;

typedef struct formsim_blob {
  int32_t color_id;
  double cx_px, cy_px, area_px;
  int32_t left_px, top_px, right_px, bottom_px; /* [left, right) x [top, bottom) */
} formsim_blob;

typedef struct formsim_color_target {
  int32_t id;
  double hue_deg;
} formsim_color_target;

typedef struct formsim_observation {
  double t_s;
  int32_t robot_id;
  int32_t camera_fresh; /* a new frame was delivered since the last control tick */
  const formsim_blob* blobs;
  int32_t n_blobs;
  double fx_px, fy_px, cx_px, cy_px;         /* the camera's pinhole intrinsics ... */
  int32_t camera_width_px, camera_height_px; /* ... and its frames' size */
  formsim_image_view image;     /* the latest delivered frame; rgba NULL before the first */
  double image_t_s;             /* when it was captured */
  double pan_rad;               /* pan encoder */
  const double* laser_ranges_m; /* first beam at -laser_fov_rad/2 (right) */
  int32_t n_laser;
  double laser_fov_rad, laser_range_max_m;
  const double* sonar_ranges_m;
  int32_t n_sonar;
  double odometry_x_m, odometry_y_m, odometry_yaw_rad; /* in the odometry frame */
  const int32_t* heartbeat_ids;                        /* heard this tick, ascending */
  int32_t n_heartbeats;
  const int32_t* conductor_ids;            /* conductor messages heard this tick ... */
  const char* const* conductor_formations; /* ... and the formation each announces */
  int32_t n_conductor;
  const char* order_switch_to; /* an operator's order to switch formation, or NULL */
  int32_t has_order_speed;     /* an operator's order of conductor speed ... */
  double order_speed_m_s;      /* ... in m/s */
  /* The robot's own model, in B (formsim/robot_geometry.h); the same every tick. */
  double camera_mount_x_m, camera_mount_y_m;
  double laser_mount_x_m, laser_mount_y_m;
  double marker_x_m, marker_y_m, marker_radius_m;
  double chassis_center_x_m, chassis_center_y_m, chassis_half_length_m, chassis_half_width_m;
  const double* sonar_yaw_rad; /* n_sonar of them */
} formsim_observation;

#define FORMSIM_MAX_WATCH_IDS 16
#define FORMSIM_MAX_FORMATION_NAME 64

/* The controller's output; formsim zeroes it before each step (friend_id = -1). */
typedef struct formsim_command {
  double tspeed_m_s;
  double rspeed_rad_s;
  double pan_target_rad;
  int32_t pan_velocity_mode; /* non-zero: pan at pan_rate_rad_s instead of to pan_target_rad */
  double pan_rate_rad_s;
  int32_t watch_ids[FORMSIM_MAX_WATCH_IDS]; /* marker colours to find in the next frame */
  int32_t n_watch_ids;
  int32_t send_heartbeat;
  int32_t send_conductor; /* announce conductor_formation as the conductor */
  char conductor_formation[FORMSIM_MAX_FORMATION_NAME];
  /* Telemetry: what the controller believes, for logs and scoring. */
  int32_t conductor;
  int32_t friend_id;
  double camangle_rad;
} formsim_command;

/* Every plugin. */
uint32_t formsim_plugin_abi_version(void);

/* A controller plugin. */
void* formsim_controller_create(int32_t robot_id, const formsim_param* params, int32_t n_params,
                                char* error, size_t error_size);
int32_t formsim_controller_step(void* controller, const formsim_observation* observation,
                                formsim_command* command, char* error, size_t error_size);
void formsim_controller_destroy(void* controller);
/* Optional: what the controller reports before its first step, above all the markers to find in
 * the trial's first camera frame (watch_ids; the frame is taken before any step) and its friend.
 * Called once after create(), on a zeroed command (friend_id = -1) whose speeds are ignored. */
void formsim_controller_initial_telemetry(void* controller, formsim_command* telemetry);

/* A detector plugin: at most one blob per target into blobs[0 .. capacity), count in *n_blobs. */
void* formsim_detector_create(int32_t robot_id, const formsim_param* params, int32_t n_params,
                              char* error, size_t error_size);
int32_t formsim_detector_detect(void* detector, const formsim_image_view* image,
                                const formsim_color_target* targets, int32_t n_targets,
                                formsim_blob* blobs, int32_t capacity, int32_t* n_blobs,
                                char* error, size_t error_size);
void formsim_detector_destroy(void* detector);

#ifdef __cplusplus
}
#endif

#endif /* FORMSIM_PLUGIN_H */
