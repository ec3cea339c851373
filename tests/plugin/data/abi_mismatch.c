/* A plugin built for another ABI version. */
#include "formsim/plugin.h"

uint32_t formsim_plugin_abi_version(void) { return FORMSIM_PLUGIN_ABI_VERSION + 41u; }
