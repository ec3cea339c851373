#pragma once
// `--controller IDS=plugin:PATH`, `--controller IDS=python:FILE.py` and `--detector
// IDS=plugin:PATH` (formsim run, battery, sweep) as world overrides: one
// `controller.robots.ID={plugin: "/abs/path"}` per robot, which replaces whatever the world file
// gives that robot. Batteries and sweeps hand them to their workers like any --set.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "batch/arg_error.h"

namespace formsim::app {

struct PluginFlags {
  std::vector<std::string> controllers;  // --controller values
  std::vector<std::string> detectors;    // --detector values
};
// --controller and --detector (repeatable) on `cmd`.
void add_plugin_flags(CLI::App* cmd, PluginFlags& f);
// --controller alone (formsim replay).
void add_controller_flag(CLI::App* cmd, PluginFlags& f);

// The overrides of the flags' values, in flag order. Throws batch::ArgError naming the flag and
// what is wrong (no '=', an id that is not a positive whole number, an unknown kind, a missing
// or irregular file, a robot given twice).
std::vector<std::string> plugin_overrides(const PluginFlags& f);

}  // namespace formsim::app
