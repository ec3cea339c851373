/* A controller and detector plugin for the tests, in plain C (so that the header is checked as
 * C too). Its behaviour is picked by parameters:
 *   fail_create=MSG   create() returns NULL with MSG
 *   fail_step=MSG     step() returns 3 with MSG;  fail_step_quiet=1: returns 5, no message
 *   crash=1           step() raises SIGSEGV (the crash handler tests)
 *   unterminated=1    fills conductor_formation without its NUL
 *   watch=N           n_watch_ids = N (watch_ids[i] = 100 + i for the first 16)
 *   blobs=N           the detector reports N blobs (default, or -1: one per target)
 *   wrong_id=1        the detector's blob has a colour nobody asked for
 *   alone=DIR         create() fails when DIR/<its process id> exists, else creates it (a
 *                     worker that ran a trial with a plugin must not run another)
 * Otherwise step() echoes its observation into the command (see the test) and announces the
 * parameters, "k=v;k=v", as the conductor formation. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "formsim/plugin.h"

typedef struct state {
  int32_t robot_id;
  char params[FORMSIM_MAX_FORMATION_NAME];
  const char* fail_step;
  char fail_step_text[128];
  int fail_step_quiet, crash, unterminated, watch, blobs, wrong_id, initial_watch;
  int steps;
} state;

uint32_t formsim_plugin_abi_version(void) { return FORMSIM_PLUGIN_ABI_VERSION; }


static void* create(int32_t robot_id, const formsim_param* params, int32_t n_params, char* error,
                    size_t error_size) {
  state* s = calloc(1, sizeof *s);
  s->robot_id = robot_id;
  s->blobs = -1;
  for (int32_t i = 0; i < n_params; ++i) {
    const char* k = params[i].key;
    const char* v = params[i].value;
    if (strcmp(k, "fail_create") == 0) {
      snprintf(error, error_size, "%s", v);
      free(s);
      return NULL;
    }
    if (strcmp(k, "fail_step") == 0) {
      snprintf(s->fail_step_text, sizeof s->fail_step_text, "%s", v);
      s->fail_step = s->fail_step_text;
    }
    if (strcmp(k, "fail_step_quiet") == 0) s->fail_step_quiet = 1;
    if (strcmp(k, "crash") == 0) s->crash = 1;
    if (strcmp(k, "alone") == 0) {
      char path[512];
      snprintf(path, sizeof path, "%s/%ld", v, (long)getpid());
      FILE* f = fopen(path, "wx"); /* fails when it exists */
      if (!f) {
        snprintf(error, error_size, "process %ld ran a trial with this plugin before", (long)getpid());
        free(s);
        return NULL;
      }
      fclose(f);
    }
    if (strcmp(k, "unterminated") == 0) s->unterminated = 1;
    if (strcmp(k, "watch") == 0) s->watch = atoi(v);
    if (strcmp(k, "blobs") == 0) s->blobs = atoi(v);
    if (strcmp(k, "wrong_id") == 0) s->wrong_id = 1;
    if (strcmp(k, "initial_watch") == 0) s->initial_watch = atoi(v);
    size_t used = strlen(s->params);
    snprintf(s->params + used, sizeof s->params - used, "%s%s=%s", used ? ";" : "", k, v);
  }
  return s;
}

void* formsim_controller_create(int32_t robot_id, const formsim_param* params, int32_t n_params,
                                char* error, size_t error_size) {
  return create(robot_id, params, n_params, error, error_size);
}

int32_t formsim_controller_step(void* controller, const formsim_observation* o, formsim_command* c,
                                char* error, size_t error_size) {
  state* s = controller;
  ++s->steps;
  if (s->crash) raise(SIGSEGV);
  if (s->fail_step) {
    snprintf(error, error_size, "%s", s->fail_step);
    return 3;
  }
  if (s->fail_step_quiet) return 5;
  /* The command must arrive zeroed, with friend_id -1. */
  if (c->tspeed_m_s != 0.0 || c->n_watch_ids != 0 || c->friend_id != -1 ||
      c->conductor_formation[0] != '\0') {
    snprintf(error, error_size, "command not zeroed before step");
    return 1;
  }
  c->tspeed_m_s = o->t_s;
  c->rspeed_rad_s = o->n_blobs > 0 ? o->blobs[o->n_blobs - 1].cx_px : -1.0;
  c->pan_target_rad = o->pan_rad;
  c->pan_velocity_mode = o->has_order_speed;
  c->pan_rate_rad_s = o->order_speed_m_s;
  if (s->watch) {
    c->n_watch_ids = s->watch;
    for (int i = 0; i < s->watch && i < FORMSIM_MAX_WATCH_IDS; ++i) c->watch_ids[i] = 100 + i;
  } else {
    for (int32_t i = 0; i < o->n_heartbeats && i < FORMSIM_MAX_WATCH_IDS; ++i)
      c->watch_ids[c->n_watch_ids++] = o->heartbeat_ids[i];
  }
  c->send_heartbeat = o->camera_fresh;
  c->send_conductor = 1;
  if (s->unterminated)
    memset(c->conductor_formation, 'x', sizeof c->conductor_formation);
  else if (o->order_switch_to)
    snprintf(c->conductor_formation, sizeof c->conductor_formation, "%s", o->order_switch_to);
  else if (o->n_conductor > 0)
    snprintf(c->conductor_formation, sizeof c->conductor_formation, "%s",
             o->conductor_formations[o->n_conductor - 1]);
  else
    snprintf(c->conductor_formation, sizeof c->conductor_formation, "%s", s->params);
  c->conductor = o->robot_id == s->robot_id;
  c->friend_id = o->n_laser > 0 ? (int32_t)o->laser_ranges_m[o->n_laser - 1] : -1;
  c->camangle_rad = o->n_sonar > 0 ? o->sonar_ranges_m[0] + o->odometry_yaw_rad : 0.0;
  if (o->image.rgba) c->camangle_rad += o->image.rgba[0] + o->image.width_px;
  return 0;
}

void formsim_controller_destroy(void* controller) { free(controller); }

/* With initial_watch=ID: looks for ID in the first frame and names it its friend. */
void formsim_controller_initial_telemetry(void* controller, formsim_command* telemetry) {
  const state* s = controller;
  if (s->initial_watch <= 0) return;
  telemetry->watch_ids[0] = s->initial_watch;
  telemetry->n_watch_ids = 1;
  telemetry->friend_id = s->initial_watch;
}

void* formsim_detector_create(int32_t robot_id, const formsim_param* params, int32_t n_params,
                              char* error, size_t error_size) {
  return create(robot_id, params, n_params, error, error_size);
}

int32_t formsim_detector_detect(void* detector, const formsim_image_view* image,
                                const formsim_color_target* targets, int32_t n_targets,
                                formsim_blob* blobs, int32_t capacity, int32_t* n_blobs,
                                char* error, size_t error_size) {
  state* s = detector;
  if (s->fail_step) {
    snprintf(error, error_size, "%s", s->fail_step);
    return 3;
  }
  const int32_t n = s->blobs != -1 ? s->blobs : n_targets;
  for (int32_t i = 0; i < n && i < capacity; ++i) {
    formsim_blob b;
    memset(&b, 0, sizeof b);
    b.color_id = s->wrong_id ? 999 : targets[i].id;
    b.cx_px = image->width_px / 2.0;
    b.cy_px = image->height_px / 2.0;
    b.area_px = targets[i].hue_deg;
    b.left_px = 1;
    b.top_px = 2;
    b.right_px = 3;
    b.bottom_px = 4;
    blobs[i] = b;
  }
  *n_blobs = n;
  return 0;
}

void formsim_detector_destroy(void* detector) { free(detector); }
