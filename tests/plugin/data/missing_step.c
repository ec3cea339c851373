/* A controller plugin without formsim_controller_step (the loader must say so). */
#include <stddef.h>

#include "formsim/plugin.h"

uint32_t formsim_plugin_abi_version(void) { return FORMSIM_PLUGIN_ABI_VERSION; }
void* formsim_controller_create(int32_t robot_id, const formsim_param* params, int32_t n_params,
                                char* error, size_t error_size) {
  (void)robot_id, (void)params, (void)n_params, (void)error, (void)error_size;
  return NULL;
}
void formsim_controller_destroy(void* controller) { (void)controller; }
