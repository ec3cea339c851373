#include "batch/summary_reader.h"

#include <filesystem>

#include "batch/json_read.h"
#include "batch/report_text.h"
#include "core/diagnostics.h"
#include "io/atomic_file.h"

namespace formsim::batch {
namespace {

namespace fs = std::filesystem;
using json::Json;
using json::opt_number;
using json::opt_string;
using json::required;

constexpr const char* kFailureFile = "failure.txt";
constexpr const char* kWorkerCrashFile = "worker-crash.txt";

}  // namespace

RunRow parse_summary(std::string_view json_text, const std::string& world, int seed) {
  const Json j = json::parse_object(json_text);
  RunRow r;
  r.world = world;
  r.seed = seed;
  try {
    r.perception = opt_string(j, "perception");
    if (const auto m = j.find("robot_model"); m != j.end() && m->is_object()) {
      r.robot_model = opt_string(*m, "name");
      r.robot_size_m = opt_number(*m, "size_m");
    }
    const Json& ft2 = required(j, "ft2_m");
    if (!ft2.is_array()) throw Error("'ft2_m' is not a list");
    for (const auto& f : ft2) {
      if (f.is_null())
        r.ft2_m.emplace_back(std::nullopt);
      else if (f.is_number())
        r.ft2_m.emplace_back(f.get<double>());
      else
        throw Error("'ft2_m' holds a non-number");
    }
    required(j, "pct_in_formation_after_ft2");
    r.pct_in_formation_after_ft2 = opt_number(j, "pct_in_formation_after_ft2");
    const Json& success = required(j, "success");
    if (!success.is_boolean()) throw Error("'success' is not a boolean");
    r.success = success.get<bool>();
    r.failure_reason = opt_string(j, "failure_reason");
    if (!r.success && r.failure_reason.empty()) r.failure_reason = "unsuccessful";
    if (r.success) r.failure_reason.clear();
    required(j, "sim_seconds");
    required(j, "wall_seconds");
    r.sim_s = opt_number(j, "sim_seconds");
    r.wall_s = opt_number(j, "wall_seconds");
    if (const auto d = j.find("detection"); d != j.end() && !d->is_null()) {
      if (!d->is_object()) throw Error("'detection' is not an object");
      r.detection_precision = opt_number(*d, "precision");
      r.detection_recall = opt_number(*d, "recall");
      r.bearing_error_rad_rms = opt_number(*d, "bearing_error_rad_rms");
      r.centroid_error_px_rms = opt_number(*d, "centroid_error_px_rms");
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(e.what());
  }
  return r;
}

std::optional<RunRow> read_summary(const Job& job, std::string* problem) {
  const fs::path p = job.dir / "summary.json";
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    if (problem) *problem = "worker wrote no summary.json";
    return std::nullopt;
  }
  try {
    RunRow r = parse_summary(read_text(p), job.world, job.seed);
    r.levels = job.levels;
    return r;
  } catch (const std::exception& e) {
    if (problem) {
      *problem = "garbled summary.json: ";
      *problem += e.what();
    }
    return std::nullopt;
  }
}

RunRow failed_row(const Job& job, std::string reason) {
  RunRow r;
  r.world = job.world;
  r.seed = job.seed;
  r.levels = job.levels;
  r.success = false;
  r.failure_reason = std::move(reason);
  return r;
}

void record_failure(const Job& job, const std::string& reason) {
  io::write_file_atomic(job.dir / kFailureFile, reason + "\n");
}

void record_worker_crash(const Job& job, const std::string& what) {
  io::write_file_atomic(job.dir / kWorkerCrashFile, what + "\n");
}

void clear_failure(const Job& job) {
  std::error_code ec;
  fs::remove(job.dir / kFailureFile, ec);
  fs::remove(job.dir / kWorkerCrashFile, ec);
}

bool has_failure(const Job& job) {
  std::error_code ec;
  return fs::is_regular_file(job.dir / kFailureFile, ec);
}

std::optional<RunRow> read_run(const Job& job) {
  if (!has_failure(job)) return read_summary(job);
  std::string reason = read_text(job.dir / kFailureFile);
  if (!reason.empty() && reason.back() == '\n') reason.pop_back();
  return failed_row(job, std::move(reason));
}

}  // namespace formsim::batch
