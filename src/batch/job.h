#pragma once
// One run of a plan: a world file, a seed and the --set overrides that make it, with the
// directory that holds its outputs. The directory is the run's resume key: the run is done when
// DIR/summary.json parses.
#include <filesystem>
#include <string>
#include <vector>

namespace formsim::batch {

struct Job {
  std::string world;           // the world's name (its file's stem), for rows and progress
  std::filesystem::path file;  // the world file
  int seed = 0;
  std::vector<std::string> sets;    // this run's --set overrides, in order
  std::vector<std::string> levels;  // per factor of the plan, the level's text (none: battery)
  std::filesystem::path dir;        // its output directory
  std::string label;                // progress text after the world name ("" for none)
};

}  // namespace formsim::batch
