// Numbers in user files are read the same whatever the process locale (from_chars).
#include <gtest/gtest.h>

#include "core/common/numbers.h"

namespace scs {
namespace {

TEST(ParseDouble, ReadsWholeFiniteNumbersOnly) {
  EXPECT_EQ(parse_double("0.5"), 0.5);
  EXPECT_EQ(parse_double("+1.5"), 1.5);
  EXPECT_EQ(parse_double("-2e-3"), -2e-3);
  EXPECT_EQ(parse_double("7"), 7.0);
  EXPECT_FALSE(parse_double(""));
  EXPECT_FALSE(parse_double("+"));
  EXPECT_FALSE(parse_double("++1"));
  EXPECT_FALSE(parse_double("0,5"));  // a decimal comma is not a number in a file
  EXPECT_FALSE(parse_double("0.5m"));
  EXPECT_FALSE(parse_double("nan"));
  EXPECT_FALSE(parse_double("inf"));
  EXPECT_FALSE(parse_double("1e999"));
}

}  // namespace
}  // namespace scs
