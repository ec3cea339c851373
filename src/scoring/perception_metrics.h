#pragma once
// Detection quality of a perception path (the pixel pipeline or the oracle) over a run's
// perception rows: precision, recall and the bearing and centroid error statistics that
// summary.json reports. Pure functions of the rows.
#include <vector>

#include "io/trial_record.h"

namespace formsim::scoring {

enum class PerceptionPath { vision, oracle };

io::DetectionStats detection_stats(const std::vector<io::PerceptionRow>& rows, PerceptionPath path);

}  // namespace formsim::scoring
