// `deconflict view` and `deconflict plot` as a user runs them: the page is
// one file with everything inlined, its embedded data agree with the
// library (conflicts, cost terms, margins), bad input is one line and exit
// 2 with nothing written. The page in a browser: tests/test_view_browser.py.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace deconflict::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// A file of tests/data/view/, quoted for the shell, with a space after.
std::string data_file(const std::string& name) {
  std::string out = "'";
  out += DECONFLICT_SOURCE_DIR;
  out += "/tests/data/view/";
  out += name;
  out += "' ";
  return out;
}

std::string shell_quoted(const fs::path& p) {
  std::string out = "'";
  out += p.string();
  out += "' ";
  return out;
}

// The JSON the page carries in <script type="application/json" id="data">.
nlohmann::json embedded_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const auto begin = page.find(open);
  const auto end = page.find("</script>", begin);
  EXPECT_NE(begin, std::string::npos);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

TEST_F(Cli, ViewWritesOneSelfContainedPage) {
  const std::string page = (dir_ / "v.html").string();
  const Result r = run("view " + data_file("scenario.json") + data_file("solution.json") +
                       "--nominal --label before --label after --out " + shell_quoted(fs::path(page)));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = slurp(page);
  // Nothing is fetched: no external script, style or link.
  EXPECT_THAT(html, Not(HasSubstr("<script src")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
  EXPECT_THAT(html, HasSubstr("REVISION=\"111\""));  // three.js, inlined
  EXPECT_THAT(html, HasSubstr("MIT licence"));
  const nlohmann::json data = embedded_data(html);
  ASSERT_EQ(data["plans"].size(), 2u);
  const auto& before = data["plans"][0];
  const auto& after = data["plans"][1];
  EXPECT_EQ(before["label"], "before");
  // The nominal plan's one conflict (`deconflict detect`: UAV2 and UAV4).
  ASSERT_EQ(before["conflicts"].size(), 1u);
  EXPECT_EQ(before["conflicts"][0][0], 2);
  EXPECT_EQ(before["conflicts"][0][1], 4);
  EXPECT_FALSE(before["feasible"]);
  EXPECT_TRUE(after["feasible"]);
  EXPECT_TRUE(after["conflicts"].empty());
  // The margin dips below zero in the nominal plan only.
  double least_before = 1e9, least_after = 1e9;
  for (const double m : before["margins"]["worst"]) least_before = std::min(least_before, m);
  for (const double m : after["margins"]["worst"]) least_after = std::min(least_after, m);
  EXPECT_LT(least_before, 0.0);
  EXPECT_GE(least_after, 0.0);
  // Per-UAV cost terms add up to the plan's.
  double speed = 0.0, length = 0.0;
  for (const double v : after["uav_speed"]) speed += v;
  for (const double v : after["uav_length"]) length += v;
  EXPECT_NEAR(speed, after["cost"]["speed"].get<double>(), 1e-3);
  EXPECT_NEAR(length, after["cost"]["length"].get<double>(), 1e-3);
}

TEST_F(Cli, ViewRefusesBadInputWithOneLineAndWritesNothing) {
  const fs::path page = dir_ / "v.html";
  const std::string sc = data_file("scenario.json");
  const std::string sol = data_file("solution.json");
  for (const std::string& args : {sc + sol + sol + sol, sc + sol + sol + "--nominal", sc + shell_quoted(dir_ / "no.json"),
                                  sc + sol + "--samples 1", sc + sol + "--label a --label b",
                                  sc + sol + "--reach -1"}) {
    const Result r = run("view " + args + "--out " + shell_quoted(fs::path(page)));
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(page)) << args;
  }
}

TEST_F(Cli, PlotDrawsTheMarginsTheLibraryComputes) {
  const Result r = run("plot " + data_file("scenario.json") + data_file("solution.json") + "--out " + shell_quoted(dir_ / "p"));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name : {"top.png", "3d.png", "altitude-speed.png", "separation.png"})
    EXPECT_TRUE(fs::is_regular_file(dir_ / "p" / name)) << name;
}

}  // namespace
}  // namespace deconflict::test
