// PluginLibrary: real dlopen of real shared libraries built from data/.
#include "plugin/plugin_library.h"

#include <gtest/gtest.h>

#include <string>

#include "formsim/error.h"

namespace formsim::plugin {
namespace {

constexpr PluginKinds kController{true, false};
constexpr PluginKinds kBoth{true, true};

// The message open() throws, or "" when it opens.
std::string open_error(const std::filesystem::path& path, PluginKinds kinds) {
  try {
    PluginLibrary::open(path, kinds);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(PluginLibrary, OpensAGoodPluginWithEveryFunction) {
  const auto lib = PluginLibrary::open(TEST_PLUGIN, kBoth);
  EXPECT_TRUE(lib->path().is_absolute());
  EXPECT_NE(lib->controller().create, nullptr);
  EXPECT_NE(lib->controller().step, nullptr);
  EXPECT_NE(lib->controller().destroy, nullptr);
  EXPECT_NE(lib->detector().create, nullptr);
  EXPECT_NE(lib->detector().detect, nullptr);
  EXPECT_NE(lib->detector().destroy, nullptr);
}

TEST(PluginLibrary, BindsOnlyTheKindsAskedFor) {
  const auto lib = PluginLibrary::open(TEST_PLUGIN, kController);
  EXPECT_NE(lib->controller().step, nullptr);
  EXPECT_EQ(lib->detector().detect, nullptr);
}

TEST(PluginLibrary, GlobalScopeOpensToo) {
  EXPECT_NE(PluginLibrary::open(TEST_PLUGIN, kController, SymbolScope::global), nullptr);
}

TEST(PluginLibrary, MissingFile) {
  EXPECT_EQ(open_error("/nonexistent/libnothing.so", kController),
            "plugin /nonexistent/libnothing.so: no such file");
}

TEST(PluginLibrary, Directory) {
  EXPECT_EQ(open_error("/tmp", kController), "plugin /tmp: not a regular file");
}

TEST(PluginLibrary, NotASharedLibraryGivesDlerrorsText) {
  const std::string e = open_error(TEST_NOT_A_LIBRARY, kController);
  EXPECT_EQ(e.rfind(std::string("plugin ") + TEST_NOT_A_LIBRARY + ": cannot load: ", 0), 0u) << e;
  EXPECT_NE(e.find("not_a_library.so"), std::string::npos) << e;  // dlerror names the file
}

TEST(PluginLibrary, MissingSymbolIsNamed) {
  EXPECT_EQ(open_error(TEST_PLUGIN_MISSING_STEP, kController),
            std::string("plugin ") + TEST_PLUGIN_MISSING_STEP +
                " does not export formsim_controller_step()");
}

TEST(PluginLibrary, DetectorSymbolsAreCheckedWhenADetectorIsWanted) {
  EXPECT_EQ(open_error(TEST_PLUGIN_MISSING_STEP, {false, true}),
            std::string("plugin ") + TEST_PLUGIN_MISSING_STEP +
                " does not export formsim_detector_create()");
}

TEST(PluginLibrary, AbiMismatchSaysBothVersions) {
  EXPECT_EQ(open_error(TEST_PLUGIN_ABI_MISMATCH, kController),
            std::string("plugin ") + TEST_PLUGIN_ABI_MISMATCH +
                " was built for plugin ABI version 42, this formsim has version 1 (rebuild it "
                "against formsim/plugin.h)");
}

}  // namespace
}  // namespace formsim::plugin
