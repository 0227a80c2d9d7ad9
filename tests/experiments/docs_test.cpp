// docs/experiments.md against the code: the grid keys and the results columns it lists are the
// option table's and result_columns(), in their order, and its header line is a run's.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "epobvh/experiments/config.h"
#include "epobvh/experiments/results.h"
#include "epobvh/experiments/run.h"
#include "test_support.h"

namespace epobvh {
namespace {

// The `quoted` words of `text`, in order.
std::vector<std::string> code_words(const std::string& text) {
  std::vector<std::string> words;
  for (std::size_t a = text.find('`'); a != std::string::npos; a = text.find('`', a + 1)) {
    const std::size_t b = text.find('`', a + 1);
    if (b == std::string::npos) break;
    words.push_back(text.substr(a + 1, b - a - 1));
    a = b;
  }
  return words;
}

std::string experiments_md() {
  const std::string doc = test::source_text("docs/experiments.md");
  EXPECT_FALSE(doc.empty()) << "docs/experiments.md not found under " << EPOBVH_SOURCE_DIR;
  return doc;
}

TEST(ExperimentDocs, GridKeysAreTheTables) {
  const std::string doc = experiments_md();
  const std::size_t at = doc.find("\nGrid keys: ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(code_words(doc.substr(at, doc.find('\n', at + 1) - at)), grid_parameters());
}

// The keys of the example's [costs] block.
TEST(ExperimentDocs, CostKeysAreTheTables) {
  const std::string doc = experiments_md();
  const std::size_t at = doc.find("\n[costs]");
  ASSERT_NE(at, std::string::npos);
  const std::string costs = doc.substr(at, doc.find("\n\n", at) - at);
  for (const BuildOption& row : build_options()) {
    const bool documented = costs.find("\n" + std::string(row.key) + " = ") != std::string::npos;
    EXPECT_EQ(documented, row.config == ConfigTable::costs) << row.key;
  }
}

// Every column, in order: the first cell of each row of the table under "## The results".
TEST(ExperimentDocs, ResultsColumnsAreTheCodes) {
  const std::string doc = experiments_md();
  const std::size_t at = doc.find("\n## The results");
  ASSERT_NE(at, std::string::npos);
  std::istringstream in(doc.substr(at + 1));
  std::string line;
  std::getline(in, line);  // the heading
  std::vector<std::string> columns;
  while (std::getline(in, line) && line.rfind("## ", 0) != 0) {
    if (line.rfind("| `", 0) != 0) continue;
    for (const std::string& w : code_words(line.substr(0, line.find(" | ", 2))))
      columns.push_back(w);
  }
  EXPECT_EQ(columns, result_columns());
}

// The header line the doc shows is the first line of a real run's results.csv.
TEST(ExperimentDocs, CsvHeaderIsARunsHeader) {
  const std::string doc = experiments_md();
  const std::size_t at = doc.find("The CSV has this header line");
  ASSERT_NE(at, std::string::npos);
  const std::size_t open = doc.find("```\n", at);
  ASSERT_NE(open, std::string::npos);
  const std::string documented = doc.substr(open + 4, doc.find('\n', open + 4) - open - 4);

  test::TempDir dir;
  const ExperimentConfig c = parse_config_text(
      "[[scene]]\nspec = \"builtin:room?tris=200\"\n[[rays]]\ntype = \"ao\"\ncount = 10\n"
      "[[builder]]\nname = \"median\"\n",
      dir.file("h.toml"));
  const RunSummary s = run_experiment(c, dir.file("out"), {.threads = 1, .progress = nullptr});
  std::ifstream in(s.results_csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(documented, header);
}

}  // namespace
}  // namespace epobvh
