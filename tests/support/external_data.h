#pragma once
// Tests that read the external robot data (test_paths.h: external_data_dir()).
#include <gtest/gtest.h>

#include <string>

#include "support/test_paths.h"

// First line of a test that reads the external robot data: skips with the reason when it
// is absent, or fails when SCS_REQUIRE_EXTERNAL_DATA=1.
#define SCS_NEEDS_EXTERNAL_DATA()                                                     \
  do {                                                                                \
    if (const std::string why = ::scs::test::missing_external_data(); !why.empty()) { \
      if (::scs::test::external_data_required()) {                                    \
        FAIL() << why << " (SCS_REQUIRE_EXTERNAL_DATA=1)";                            \
      } else {                                                                        \
        GTEST_SKIP() << why;                                                          \
      }                                                                               \
    }                                                                                 \
  } while (false)
