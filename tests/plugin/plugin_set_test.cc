// PluginSet: every plugin of a world loaded and checked up front, problems located at the keys.
#include "plugin/plugin_set.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace formsim::plugin {
namespace {

model::PluginRef ref(const std::string& path, int line,
                     model::PluginRef::Kind kind = model::PluginRef::Kind::shared_library) {
  model::PluginRef r;
  r.kind = kind;
  r.path = path;
  r.where = {"world.yaml", line, 7};
  return r;
}

// The conductor formation the test plugin announces: its parameters, "k=v;k=v".
std::string params_seen(formsim::Controller& c) {
  Telemetry tel;
  return c.step(Observation{}, tel).outbox.conductor->formation;
}

// Sets an environment variable for the scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value)
      ::setenv(name, value, 1);
    else
      ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_.empty())
      ::unsetenv(name_);
    else
      ::setenv(name_, old_.c_str(), 1);
  }

 private:
  const char* name_;
  std::string old_;
};

TEST(PluginSet, EmptyWorldHasNoPlugins) {
  Diagnostics d;
  const PluginSet set = PluginSet::load(model::World{}, d);
  EXPECT_TRUE(d.ok());
  EXPECT_TRUE(set.empty());
  EXPECT_EQ(set.make_controller(1), nullptr);
  EXPECT_EQ(set.make_detector(1), nullptr);
}

TEST(PluginSet, MakesControllersAndDetectorsForTheirRobotsOnly) {
  model::World w;
  w.controller_plugins[2] = ref(TEST_PLUGIN, 3);
  w.controller_plugins[2].params = {{"gain", "2"}};
  w.controller_plugins[3] = ref(TEST_PLUGIN, 5);
  w.detector_plugins[3] = ref(TEST_PLUGIN, 8);
  Diagnostics d;
  const PluginSet set = PluginSet::load(w, d);
  ASSERT_TRUE(d.ok()) << d.format_all();
  EXPECT_FALSE(set.empty());
  EXPECT_EQ(set.make_controller(1), nullptr);
  const auto c2 = set.make_controller(2);
  ASSERT_NE(c2, nullptr);
  EXPECT_EQ(params_seen(*c2), "gain=2");
  EXPECT_NE(set.make_controller(3), nullptr);
  EXPECT_EQ(set.make_detector(2), nullptr);
  EXPECT_NE(set.make_detector(3), nullptr);
}

TEST(PluginSet, AdaptersKeepTheLibraryLoaded) {
  std::unique_ptr<formsim::Controller> c;
  {
    model::World w;
    w.controller_plugins[2] = ref(TEST_PLUGIN, 3);
    Diagnostics d;
    c = PluginSet::load(w, d).make_controller(2);
  }  // the set is gone; the adapter's shared_ptr holds the library
  EXPECT_EQ(params_seen(*c), "");
}

TEST(PluginSet, EveryProblemIsReportedAtItsKeyInOnePass) {
  model::World w;
  w.controller_plugins[1] = ref("/nonexistent/libx.so", 3);
  w.controller_plugins[2] = ref(TEST_PLUGIN_ABI_MISMATCH, 6);
  w.controller_plugins[3] = ref(TEST_PLUGIN_MISSING_STEP, 9);
  w.controller_plugins[4] = ref(TEST_PLUGIN_MISSING_STEP, 12);  // the same library: both told
  w.detector_plugins[5] = ref(TEST_NOT_A_LIBRARY, 15);
  Diagnostics d;
  const PluginSet set = PluginSet::load(w, d);
  ASSERT_EQ(d.items().size(), 5u) << d.format_all();
  const std::string all = d.format_all();
  EXPECT_NE(all.find("world.yaml:3:7: error: plugin /nonexistent/libx.so: no such file\n"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("world.yaml:6:7: error: plugin " + std::string(TEST_PLUGIN_ABI_MISMATCH) +
                     " was built for plugin ABI version 42"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("world.yaml:9:7: error: plugin " + std::string(TEST_PLUGIN_MISSING_STEP) +
                     " does not export formsim_controller_step()"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("world.yaml:12:7: error: plugin " + std::string(TEST_PLUGIN_MISSING_STEP) +
                     " does not export formsim_controller_step()"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("world.yaml:15:7: error: plugin " + std::string(TEST_NOT_A_LIBRARY) +
                     ": cannot load: "),
            std::string::npos)
      << all;
}

TEST(PluginSet, ALibraryUsedAsBothKindsMustHaveBoth) {
  model::World w;
  w.controller_plugins[1] = ref(TEST_PLUGIN_MISSING_STEP, 3);
  w.detector_plugins[1] = ref(TEST_PLUGIN_MISSING_STEP, 6);
  Diagnostics d;
  PluginSet::load(w, d);
  EXPECT_EQ(d.items().size(), 2u) << d.format_all();
}

TEST(PluginSet, CreateFailureThrowsFromTheFactory) {
  model::World w;
  w.controller_plugins[2] = ref(TEST_PLUGIN, 3);
  w.controller_plugins[2].params = {{"fail_create", "needs a friend"}};
  Diagnostics d;
  const PluginSet set = PluginSet::load(w, d);
  ASSERT_TRUE(d.ok());
  try {
    set.make_controller(2);
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("(robot 2): needs a friend"), std::string::npos);
  }
}

TEST(PluginSet, PythonWithoutTheBridgeIsALocatedError) {
  const ScopedEnv env("FORMSIM_PYTHON_BRIDGE", "/nonexistent/libformsim_python_bridge.so");
  model::World w;
  w.controller_plugins[2] = ref("/abs/follow.py", 4, model::PluginRef::Kind::python);
  w.controller_plugins[3] = ref("/abs/follow.py", 7, model::PluginRef::Kind::python);
  Diagnostics d;
  PluginSet::load(w, d);
  EXPECT_EQ(d.format_all(),
            "world.yaml:4:7: error: python controllers need the Python bridge "
            "(FORMSIM_PYTHON_BRIDGE=/nonexistent/libformsim_python_bridge.so)\n"
            "world.yaml:7:7: error: python controllers need the Python bridge "
            "(FORMSIM_PYTHON_BRIDGE=/nonexistent/libformsim_python_bridge.so)\n");
}

// The bridge is an ordinary controller plugin that gets the file first; the test plugin stands
// in for it and shows the parameters it was given.
TEST(PluginSet, PythonLoadsTheBridgeWithTheFileFirst) {
  const ScopedEnv env("FORMSIM_PYTHON_BRIDGE", TEST_PLUGIN);
  model::World w;
  w.controller_plugins[2] = ref("/abs/f.py", 4, model::PluginRef::Kind::python);
  w.controller_plugins[2].params = {{"k", "v"}};
  Diagnostics d;
  const PluginSet set = PluginSet::load(w, d);
  ASSERT_TRUE(d.ok()) << d.format_all();
  const auto c = set.make_controller(2);
  EXPECT_EQ(params_seen(*c), "file=/abs/f.py;k=v");
}

// The plugin ABI's colour target holds one hue, so a plugin cannot be asked for two-band markers.
TEST(PluginSet, DetectorPluginsCannotLookForTwoBandMarkers) {
  model::World w;
  w.appearance.marker.bands = 2;
  w.detector_plugins[3] = ref(TEST_PLUGIN, 8);
  w.controller_plugins[2] = ref(TEST_PLUGIN, 3);  // a controller plugin is fine
  Diagnostics d;
  const PluginSet set = PluginSet::load(w, d);
  EXPECT_EQ(d.format_all(),
            "world.yaml:8:7: error: a detector plugin gets one hue per marker (plugin ABI 1), so "
            "it cannot look for two-band markers ('appearance.marker.bands: 2')\n");
}

TEST(PluginSet, PythonDetectorsAreNotSupported) {
  model::World w;
  w.detector_plugins[2] = ref("/abs/d.py", 4, model::PluginRef::Kind::python);
  Diagnostics d;
  PluginSet::load(w, d);
  EXPECT_EQ(d.format_all(),
            "world.yaml:4:7: error: a detector cannot be a Python file (give a shared library)\n");
}

TEST(PythonBridgePath, SearchesNextToTheBinary) {
  const ScopedEnv env("FORMSIM_PYTHON_BRIDGE", nullptr);
  std::vector<std::filesystem::path> searched;
  python_bridge_path(&searched);
  ASSERT_EQ(searched.size(), 2u);
  const auto exe_dir = std::filesystem::read_symlink("/proc/self/exe").parent_path();
  EXPECT_EQ(searched[0],
            (exe_dir / "../../python/formsim/libformsim_python_bridge.so").lexically_normal());
  EXPECT_EQ(searched[1],
            (exe_dir / "../lib/formsim/libformsim_python_bridge.so").lexically_normal());
}

TEST(PythonBridgePath, TheEnvironmentVariableWins) {
  const ScopedEnv env("FORMSIM_PYTHON_BRIDGE", TEST_PLUGIN);
  EXPECT_EQ(python_bridge_path(), std::filesystem::path(TEST_PLUGIN));
}

}  // namespace
}  // namespace formsim::plugin
