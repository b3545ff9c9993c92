// The README's optimizer tables (each after a line "<!-- optimizer table -->")
// and the registry name the same optimizers: a row for each registered one
// (a family row `nlopt:NAME` names its members in backquotes), and no row
// for one that is not registered.
#include "optimizers/registry.hpp"

#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace deconflict {
namespace {

struct Row {
  std::string name;  // the first cell, without its backquotes
  std::string what;  // the rest of the line
};

// The rows of every table following the marker line in the file at `path`.
std::vector<Row> optimizer_rows(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  const std::regex row(R"(^\| `([^`]+)`[^|]*\|(.*)$)");
  bool marked = false, in_table = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "<!-- optimizer table -->") {
      marked = true;
      continue;
    }
    in_table = (marked || in_table) && line.starts_with("|");
    marked = false;
    std::smatch m;
    if (in_table && std::regex_match(line, m, row)) rows.push_back({m[1], m[2]});
  }
  return rows;
}

// Whether `rows` name `optimizer`: its own row, or its family's ("F:NAME")
// naming it as `X` for "F:X".
bool named(const std::vector<Row>& rows, const std::string& optimizer) {
  const std::size_t colon = optimizer.find(':');
  for (const Row& r : rows) {
    if (r.name == optimizer) return true;
    if (colon != std::string::npos && r.name == optimizer.substr(0, colon) + ":NAME" &&
        r.what.find('`' + optimizer.substr(colon + 1) + '`') != std::string::npos)
      return true;
  }
  return false;
}

// What is wrong between `rows` and the registered `names`, one line each.
std::vector<std::string> mismatches(const std::vector<Row>& rows, const std::vector<std::string>& names) {
  std::vector<std::string> wrong;
  const std::set<std::string> registered(names.begin(), names.end());
  for (const std::string& name : names)
    if (!named(rows, name)) wrong.push_back("registered but in no table: " + name);
  for (const Row& r : rows) {
    const bool family = r.name.ends_with(":NAME");
    const std::string prefix = r.name.substr(0, r.name.size() - 4);
    const bool known = family ? registered.lower_bound(prefix) != registered.end() &&
                                    registered.lower_bound(prefix)->starts_with(prefix)
                              : registered.contains(r.name);
    if (!known) wrong.push_back("in a table but not registered: " + r.name);
  }
  return wrong;
}

std::vector<std::string> registered_names() {
  std::vector<std::string> names;
  for (const OptimizerEntry& e : optimizer_registry()) names.push_back(e.info.name);
  return names;
}

TEST(Readme, ItsOptimizerTablesNameEveryRegisteredOptimizerAndNoOther) {
  const std::vector<Row> rows = optimizer_rows(std::string(DECONFLICT_SOURCE_DIR) + "/README.md");
  ASSERT_GE(rows.size(), 5u) << "no optimizer tables found in README.md";
  for (const std::string& line : mismatches(rows, registered_names())) ADD_FAILURE() << "README.md: " << line;
}

TEST(Readme, TheTableCheckSeesAMissingOrAStaleRow) {
  const std::vector<Row> rows = {{"pso", "swarm"}, {"nlopt:NAME", "`LN_COBYLA`, `GN_DIRECT`"}};
  EXPECT_TRUE(mismatches(rows, {"pso", "nlopt:LN_COBYLA", "nlopt:GN_DIRECT"}).empty());
  EXPECT_EQ(mismatches(rows, {"pso", "nlopt:LN_COBYLA", "nlopt:GN_DIRECT", "ga"}),
            std::vector<std::string>{"registered but in no table: ga"});
  EXPECT_EQ(mismatches(rows, {"pso", "nlopt:LN_COBYLA", "nlopt:GN_DIRECT", "nlopt:LN_SBPLX"}),
            std::vector<std::string>{"registered but in no table: nlopt:LN_SBPLX"});
  EXPECT_EQ(mismatches(rows, {"nlopt:LN_COBYLA", "nlopt:GN_DIRECT"}),
            std::vector<std::string>{"in a table but not registered: pso"});
  EXPECT_EQ(mismatches(rows, {"pso"}),
            (std::vector<std::string>{"in a table but not registered: nlopt:NAME"}));
}

}  // namespace
}  // namespace deconflict
