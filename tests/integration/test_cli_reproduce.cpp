// `scstudio reproduce --quick` as CI runs it: a report with every table next to the
// papers' numbers, and figures that parse (SVG as XML, PNG with libpng). And the batch
// task behind Table II: an sct_trial run is the `scstudio trials` row of the same number.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <png.h>
#include <sqlite3.h>
#include <tinyxml2.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

using ::testing::HasSubstr;

constexpr const char* kFigures[] = {
    "table-ii-success",  "table-i-phases",    "fig5-completion-time", "fig6-steps",
    "fig7-intervention", "dof-mode-switches", "dof-completion-time"};

// An SVG whose root is <svg> with drawn boxes or bars and text in it.
void expect_svg_parses(const std::string& path) {
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_NE(root, nullptr) << path;
  EXPECT_STREQ(root->Name(), "svg") << path;
  EXPECT_NE(root->FirstChildElement("rect"), nullptr) << path;
  EXPECT_NE(root->FirstChildElement("text"), nullptr) << path;
}

// A PNG libpng decodes, of the figure's size, with something drawn on its white.
void expect_png_parses(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  ASSERT_NE(png_image_begin_read_from_file(&img, path.c_str()), 0) << path << ": " << img.message;
  img.format = PNG_FORMAT_GRAY;
  std::vector<png_byte> pixels(PNG_IMAGE_SIZE(img));
  ASSERT_NE(png_image_finish_read(&img, nullptr, pixels.data(), 0, nullptr), 0) << path;
  EXPECT_GE(img.width, 800u) << path;
  EXPECT_EQ(img.height, 480u) << path;
  const auto dark = std::count_if(pixels.begin(), pixels.end(), [](png_byte p) { return p < 128; });
  EXPECT_GT(dark, 1000) << path << ": nothing drawn";
}

TEST(CliReproduce, QuickReportHasEveryTableNextToThePapersNumbersAndItsFigures) {
  const std::string dir = test::make_temp_dir("cli-reproduce-quick");
  const auto r = test::run_scstudio({"reproduce", "--quick", "--out", dir, "--jobs", "2"}, 600);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("reproduce: sweep 6/6 dof:"));  // not a tty: a line per sweep
  EXPECT_THAT(r.out, HasSubstr("6 sweeps"));
  const std::string md = test::read_file(dir + "/report.md");
  // Every table, each with the paper's numbers beside ours.
  EXPECT_THAT(md, HasSubstr("## Table II: automaton success per task and robot"));
  EXPECT_THAT(md, HasSubstr("| pour | panda | 2 | "));
  EXPECT_THAT(md, HasSubstr("| pour | jaco | 2 | "));
  EXPECT_THAT(md, HasSubstr("| pour | justin | 1 | "));
  EXPECT_THAT(md, HasSubstr("| grasp and release | panda | 2 | "));
  EXPECT_THAT(md, HasSubstr("| drawer opening | jaco | 2 | "));
  EXPECT_THAT(md, HasSubstr("14/15 (93 %)"));  // the paper's Justin pour
  EXPECT_THAT(md, HasSubstr("## Table I: automaton against the synthetic expert, per phase"));
  EXPECT_THAT(md, HasSubstr("Runs: 4, "));
  EXPECT_THAT(md, HasSubstr("| 1.87 ± 0.25 | 2.06 ± 0.12 | > 0.05 |"));
  EXPECT_THAT(md, HasSubstr("## Arbitration paper, Figs. 5–7"));
  EXPECT_THAT(md, HasSubstr("| ours (adaptive) | beginner | 1 |"));
  EXPECT_THAT(md, HasSubstr("time median 240 s"));
  EXPECT_THAT(md, HasSubstr("## Adaptive DoF paper: mode switches and completion time"));
  EXPECT_THAT(md, HasSubstr("| classic | expert | 1 |"));
  EXPECT_THAT(md, HasSubstr("| adaptive | expert | 1 |"));
  EXPECT_THAT(md, HasSubstr("## Runs"));
  for (const char* f : kFigures) {
    SCOPED_TRACE(f);
    EXPECT_THAT(md, HasSubstr(std::string("figures/") + f + ".svg"));
    expect_svg_parses(dir + "/figures/" + f + ".svg");
    expect_png_parses(dir + "/figures/" + f + ".png");
  }
}

TEST(CliReproduce, WithoutOutItSaysSoAndExitsTwo) {
  const auto r = test::run_scstudio({"reproduce", "--quick"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("scstudio reproduce: --out DIR is required\nusage:"));
}

// The batch run of seed 3 is `trials` row 2: same start, same outcome, same time.
TEST(CliReproduce, AnSctTrialBatchRunIsTheTrialsRowOfItsNumber) {
  const std::string dir = test::make_temp_dir("cli-reproduce-sct-trial");
  test::write_file(dir + "/spec.yaml",
                   "id: one-trial\n"
                   "robots: [panda]\n"
                   "tasks:\n"
                   "  pour: {scene: table, kind: sct_trial, time_limit_s: 60}\n"
                   "controls:\n"
                   "  automaton: {scheme: template, template: pour, automaton: true}\n"
                   "users: [expert]\n"
                   "seeds: [3]\n");
  const auto b = test::run_scstudio(
      {"batch", "run", dir + "/spec.yaml", "--out", dir + "/one.db", "--no-progress"});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto t = test::run_scstudio(
      {"trials", "--task", "pour", "--robot", "panda", "--first", "2", "--trials", "1", "--json"});
  ASSERT_EQ(t.exit_code, 0) << t.err;
  const nlohmann::json row = nlohmann::json::parse(t.out)["rows"][0];
  ASSERT_EQ(row["trial"], 2);

  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2((dir + "/one.db").c_str(), &db, SQLITE_OPEN_READONLY, nullptr),
            SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "SELECT duration_s, success, metrics_json FROM trials", -1, &s,
                               nullptr),
            SQLITE_OK);
  ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
  const double duration_s = sqlite3_column_double(s, 0);
  const bool success = sqlite3_column_int(s, 1) != 0;
  const nlohmann::json m =
      nlohmann::json::parse(reinterpret_cast<const char*>(sqlite3_column_text(s, 2)));
  sqlite3_finalize(s);
  sqlite3_close(db);
  EXPECT_EQ(m["trial"], 2);
  EXPECT_EQ(m["start_xyz"], row["start_xyz"]);
  EXPECT_EQ(m["object_xyz"], row["object_xyz"]);
  EXPECT_EQ(m["object_final_xyz"], row["object_final_xyz"]);
  EXPECT_EQ(m["final_state"], row["final_state"]);
  EXPECT_EQ(success, row["success"].get<bool>());
  EXPECT_EQ(duration_s, row["time_s"].get<double>());
}

}  // namespace
}  // namespace scs
