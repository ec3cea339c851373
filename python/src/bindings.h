#pragma once
// The pieces of the _formsim extension: the data types (bind_types, which the bridge relies on
// too: it hands Python the Observation registered here) and the trial (bind_trial).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "formsim/image_view.h"

namespace formsim::python {

void bind_types(pybind11::module_& m);
void bind_trial(pybind11::module_& m);

// (H, W, channels) uint8, a read-only view of the frame's RGBA rows (channels 3 drops alpha by
// the strides). Its base keeps the frame's owner alive, or is `holder` when the view has none
// (the pixels then live only as long as the call that handed them out, as plugin.h says).
pybind11::object image_array(const ImageView& v, int channels, pybind11::handle holder);

}  // namespace formsim::python
