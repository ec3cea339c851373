#pragma once
// Blob is part of the public API (formsim/blob.h).
#include "formsim/blob.h"
