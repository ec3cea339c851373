#pragma once
// Transitional names: the formation geometry lives in src/formation; eval/trial.{h,cc} still
// spell the true chain as control::ChainSlot and control::assign_chain while the trial loop is
// being split into new files. Delete this header once those name formation:: themselves.
#include "formation/chain.h"

namespace formsim::control {

using formation::assign_chain;
using formation::ChainSlot;

}  // namespace formsim::control
