// `--user` takes a participant model file as well as a preset: `study run` logs its name
// as the synthetic user, `arbitration-study` runs it, and a file with a mistake is refused
// with its line, column and key (docs/synthetic-participants.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

constexpr const char* kTiny = R"(id: tiny
title: One short reach trial
design: within
order: fixed
conditions:
  - id: direct
    robot: panda
    scene: table
    control: {scheme: arbitration, method: direct}
    task: {kind: reach_grasp, time_limit_s: 2}
)";

std::string sloppy_model() {
  std::string t = test::read_file(test::assets_dir() + "/participants/beginner.yaml");
  t.replace(t.find("name: beginner"), 14, "name: sloppy");
  return t;
}

TEST(CliParticipantModel, StudyRunTakesAParticipantFileAndLogsItsName) {
  const std::string dir = test::make_temp_dir("cli-participant");
  test::write_file(dir + "/tiny.yaml", kTiny);
  test::write_file(dir + "/sloppy.yaml", sloppy_model());
  const auto r =
      test::run_scstudio({"study", "run", dir + "/tiny.yaml", "--participant", "P01", "--db",
                          dir + "/s.db", "--user", dir + "/sloppy.yaml", "--json"},
                         300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["user"], "sloppy");
  ASSERT_EQ(j["trials"].size(), 1u);
  EXPECT_EQ(j["trials"][0]["status"], "completed");

  test::write_file(dir + "/bad.yaml", "name: bad\nerror_rat: 0.1\n");
  const auto bad = test::run_scstudio({"study", "run", dir + "/tiny.yaml", "--participant", "P02",
                                       "--db", dir + "/s.db", "--user", dir + "/bad.yaml"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "scstudio study run: " + dir +
                         "/bad.yaml:2:1: unknown key 'error_rat'; did you mean 'error_rate'? "
                         "(error_rat)\n");
}

TEST(CliParticipantModel, ArbitrationStudyRunsAParticipantFile) {
  const std::string dir = test::make_temp_dir("cli-participant-arb");
  test::write_file(dir + "/sloppy.yaml", sloppy_model());
  const auto r = test::run_scstudio({"arbitration-study", "--user", dir + "/sloppy.yaml",
                                     "--method", "direct", "--kinematic", "--json"},
                                    300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["user"], "sloppy");
  const auto missing =
      test::run_scstudio({"arbitration-study", "--user", dir + "/nobody.yaml", "--kinematic"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr(dir + "/nobody.yaml: cannot read the participant file"));
}

}  // namespace
}  // namespace scs
