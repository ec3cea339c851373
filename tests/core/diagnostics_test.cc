#include "core/diagnostics.h"

#include <gtest/gtest.h>

namespace formsim {
namespace {

TEST(Diagnostics, FormatsFileLineCol) {
  Diagnostics d;
  d.error({"w.yaml", 3, 7}, "unknown key 'foo'");
  d.error({"w.yaml", 0, 0}, "missing robots");
  ASSERT_EQ(d.items().size(), 2u);
  EXPECT_EQ(d.items()[0].format(), "w.yaml:3:7: error: unknown key 'foo'");
  EXPECT_EQ(d.items()[1].format(), "w.yaml: error: missing robots");
  EXPECT_EQ(d.format_all(),
            "w.yaml:3:7: error: unknown key 'foo'\nw.yaml: error: missing robots\n");
  EXPECT_FALSE(d.ok());
}

}  // namespace
}  // namespace formsim
