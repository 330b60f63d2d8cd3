// Counting in messages (issue 13 item 2): "1 face", never "1 faces".
#include <gtest/gtest.h>

#include "fingerforge/core/text.hpp"

namespace fingerforge {
namespace {

TEST(Plural, OneIsSingularEverythingElsePlural) {
  EXPECT_EQ(plural(1, "face"), "1 face");
  EXPECT_EQ(plural(0, "face"), "0 faces");
  EXPECT_EQ(plural(2, "face"), "2 faces");
  EXPECT_EQ(plural(1323, "pose"), "1323 poses");
  EXPECT_EQ(plural(1, "degenerate face"), "1 degenerate face");
  EXPECT_EQ(plural(3, "open boundary edge"), "3 open boundary edges");
}

TEST(Plural, IrregularNounsTakeTheirPlural) {
  EXPECT_EQ(plural(1, "vertex", "vertices"), "1 vertex");
  EXPECT_EQ(plural(8, "vertex", "vertices"), "8 vertices");
  EXPECT_EQ(plural(1, "body", "bodies"), "1 body");
  EXPECT_EQ(plural(0, "body", "bodies"), "0 bodies");
}

}  // namespace
}  // namespace fingerforge
