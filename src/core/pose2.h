#pragma once
// Pose2 is part of the public API (formsim/pose2.h).
#include "core/math.h"
#include "formsim/pose2.h"
