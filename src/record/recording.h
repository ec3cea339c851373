#pragma once
// A trial's recording (`formsim run --record FILE`): at every control tick, every live robot's
// Observation (camera frame included, PNG-compressed, so losslessly) and the Command and
// Telemetry its controller answered with. `formsim replay` feeds the observations to controllers
// again, open loop (record/replay.h). The byte format is docs/record-format.md; every number is
// stored with its exact bits, so a replayed Command can be compared bit for bit.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "formsim/command.h"
#include "formsim/observation.h"
#include "formsim/robot_geometry.h"
#include "formsim/telemetry.h"
#include "io/atomic_file.h"

namespace formsim::record {

inline constexpr std::uint32_t kFormatVersion = 2;  // 2: obstacle messages

// Where the recording came from: enough to build the same controllers again.
struct RecordingHeader {
  std::string world_path;              // absolute path of the world file
  std::string world_sha256;            // of its bytes when recorded
  std::vector<std::string> overrides;  // --set (and --controller/--detector) overrides, in order
  std::uint64_t seed = 1;
};

// One robot at one control tick. `external`: its Command came from a caller
// (formsim::Trial::step), not from its controller, so a replay has nothing to compare it with.
struct RobotStep {
  bool external = false;
  formsim::Observation observation;  // its image owns its pixels; geometry from RobotAdded
  formsim::Command command;
  formsim::Telemetry telemetry;  // as the harness recorded it (watch_ids filled from the Command)
};

struct Tick {
  double t_s = 0.0;
  std::vector<RobotStep> robots;  // robot id order
};

// A robot's controller was created (at the start, or when an event added the robot).
struct RobotAdded {
  int id = 0;
  double t_s = 0.0;
  formsim::RobotGeometry geometry;
};

// Streams a recording into FILE's temporary; finish() makes FILE appear whole (an interrupted
// run leaves no partial recording). Throws formsim::Error on I/O failures.
class RecordingWriter {
 public:
  RecordingWriter(const std::filesystem::path& path, const RecordingHeader& header);
  void add_robot(const RobotAdded& robot);
  void add_tick(const Tick& tick);
  void finish();

 private:
  void put_chunk(char type, const std::string& payload);
  io::AtomicFileWriter out_;
  std::map<int, std::vector<std::uint8_t>> last_frame_rgba_;  // per robot: a repeat is a flag
  std::uint64_t ticks_ = 0;
  std::uint64_t steps_ = 0;
  std::string error_;  // the first write failure: every later call throws it again
};

// A whole recording, read and checked. Throws formsim::InputError ("FILE: error: ... at byte
// N") for a file that is not a recording, of another version, truncated or inconsistent.
struct Recording {
  RecordingHeader header;
  // In file order: each robot's RobotAdded comes before its first step.
  struct Entry {
    bool is_tick = false;
    RobotAdded added;  // when !is_tick
    Tick tick;         // when is_tick
  };
  std::vector<Entry> entries;
  std::uint64_t ticks = 0;
  std::uint64_t steps = 0;
};
Recording read_recording(const std::filesystem::path& path);
// The same from bytes (`name` stands for the file in errors); for the fuzzer and the tests.
Recording parse_recording(const std::string& bytes, const std::string& name);

}  // namespace formsim::record
