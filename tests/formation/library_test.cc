#include "formation/library.h"

#include <gtest/gtest.h>

namespace formsim::formation {
namespace {

TEST(FormationLibrary, CustomFirst) {
  FormationLibrary lib;
  lib.custom.push_back({"line", false, {}, {0.1}});
  EXPECT_FALSE(lib.lookup("line", 3)->centred);
  EXPECT_TRUE(lib.lookup("wedge", 3)->centred);
  EXPECT_FALSE(lib.lookup("nope", 3).has_value());
}

}  // namespace
}  // namespace formsim::formation
