// docs/schema.md against the schema a fresh database gets: every table and
// view it documents has exactly the documented columns (PRAGMA table_info),
// every table and view of the database is documented, and the version in
// the title is the current one. The document's three shapes are read: a
// "## name" section with a | column | type | meaning | table (a first cell
// may list several columns, "a, b, c"), the | table | columns | table of
// the training tables, and the view list "- `v_name(a, b, ...)`".
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "core/store/result_store.h"
#include "core/store/schema.h"

namespace tracer {
namespace {

namespace fs = std::filesystem;
using Columns = std::set<std::string>;

std::vector<std::string> SplitNames(const std::string& cell) {
  std::vector<std::string> out;
  std::stringstream s(cell);
  for (std::string x; std::getline(s, x, ',');) {
    x.erase(0, x.find_first_not_of(" `"));
    x.erase(x.find_last_not_of(" `") + 1);
    if (!x.empty()) out.push_back(x);
  }
  return out;
}

std::string Cell(const std::string& row, int k) {
  std::stringstream s(row);
  std::string cell;
  std::getline(s, cell, '|');  // before the first bar
  for (int i = 0; i <= k; ++i) std::getline(s, cell, '|');
  return cell;
}

std::map<std::string, Columns> Documented(const std::string& text, int* version) {
  std::map<std::string, Columns> doc;
  std::smatch m;
  if (std::regex_search(text, m, std::regex(R"(\(version (\d+)\))"))) *version = std::stoi(m[1]);
  std::stringstream lines(text);
  std::string section, line, table_kind;
  std::string view_text;
  bool in_views = false;
  while (std::getline(lines, line)) {
    if (line.rfind("## ", 0) == 0) {
      section = line.substr(3);
      in_views = section.rfind("Views", 0) == 0;
      table_kind.clear();
      continue;
    }
    if (in_views) {
      view_text += line + " ";
      continue;
    }
    if (line.rfind("| column |", 0) == 0) table_kind = "columns";
    else if (line.rfind("| table | columns |", 0) == 0) table_kind = "tables";
    else if (line.rfind("|---", 0) == 0 || line.rfind("|", 0) != 0) {
      if (line.rfind("|", 0) != 0) table_kind.clear();
    } else if (table_kind == "columns") {
      for (const std::string& c : SplitNames(Cell(line, 0))) doc[section].insert(c);
    } else if (table_kind == "tables") {
      const std::string name = SplitNames(Cell(line, 0)).at(0);
      for (const std::string& c : SplitNames(Cell(line, 1))) doc[name].insert(c);
    }
  }
  const std::regex view(R"(`(v_\w+)\(([^)]*)\)`)");
  for (auto it = std::sregex_iterator(view_text.begin(), view_text.end(), view); it != std::sregex_iterator(); ++it)
    for (const std::string& c : SplitNames((*it)[2])) doc[(*it)[1]].insert(c);
  // A view named without a column list (`v_condition`) is its table as it is.
  const std::regex table_view(R"(`v_(\w+)`)");
  for (auto it = std::sregex_iterator(view_text.begin(), view_text.end(), table_view); it != std::sregex_iterator();
       ++it)
    if (doc.count((*it)[1])) doc["v_" + (*it)[1].str()] = doc[(*it)[1]];
  return doc;
}

TEST(SchemaDocTest, EveryDocumentedTableAndViewHasExactlyTheDatabasesColumns) {
  std::ifstream in(fs::path(TRACER_SOURCE_DIR) / "docs/schema.md");
  std::stringstream text;
  text << in.rdbuf();
  int version = 0;
  const std::map<std::string, Columns> doc = Documented(text.str(), &version);
  EXPECT_EQ(version, store::CurrentSchemaVersion()) << "docs/schema.md's title names another version";

  const fs::path db = fs::temp_directory_path() / ("schema_doc_" + std::to_string(::getpid()) + ".sqlite");
  fs::remove(db);
  auto store = ResultStore::Open(db, ResultStore::Access::kReadWrite);
  std::map<std::string, Columns> actual;
  for (const auto& row : store->Query("SELECT name FROM sqlite_master WHERE type IN ('table', 'view') AND name NOT "
                                      "LIKE 'sqlite_%'").rows) {
    const std::string name = std::get<std::string>(row[0]);
    for (const auto& col : store->Query("SELECT name FROM pragma_table_info(:t)", {{":t", name}}).rows)
      actual[name].insert(std::get<std::string>(col[0]));
  }
  store.reset();
  fs::remove(db);

  for (const auto& [name, columns] : actual) {
    SCOPED_TRACE(name);
    const auto it = doc.find(name);
    ASSERT_NE(it, doc.end()) << "docs/schema.md does not document " << name;
    Columns missing, extra;
    for (const std::string& c : columns)
      if (!it->second.count(c)) missing.insert(c);
    for (const std::string& c : it->second)
      if (!columns.count(c)) extra.insert(c);
    EXPECT_TRUE(missing.empty()) << "undocumented columns: " << ::testing::PrintToString(missing);
    EXPECT_TRUE(extra.empty()) << "documented but absent: " << ::testing::PrintToString(extra);
  }
  for (const auto& [name, columns] : doc) EXPECT_TRUE(actual.count(name)) << "documented but absent: " << name;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ReadmeDocTest, TheReadmeNamesTheCurrentSchemaVersion) {
  const std::string readme = ReadText(fs::path(TRACER_SOURCE_DIR) / "README.md");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(readme, m, std::regex(R"(schema v(\d+))"))) << "README.md names no schema version";
  EXPECT_EQ(std::stoi(m[1]), store::CurrentSchemaVersion()) << "README.md names schema v" << m[1];
}

// docs/architecture.md's folder table lists exactly the folders of core/.
TEST(ArchitectureDocTest, TheFolderTableListsEveryFolderOfCore) {
  const std::string doc = ReadText(fs::path(TRACER_SOURCE_DIR) / "docs/architecture.md");
  std::set<std::string> documented, actual;
  const std::regex row(R"(\| \d+ \| `(core/\w+)` \|)");
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator(); ++it)
    documented.insert((*it)[1]);
  for (const auto& e : fs::directory_iterator(fs::path(TRACER_SOURCE_DIR) / "core"))
    if (e.is_directory()) actual.insert("core/" + e.path().filename().string());
  EXPECT_EQ(documented, actual);
}

// Every query of analysis/ reads views only (docs/architecture.md): a name
// after FROM or JOIN is a view (v_…), a pragma function or a name the
// query defines itself (WITH name AS …).
TEST(ArchitectureDocTest, EveryAnalysisQueryReadsViewsOnly) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(TRACER_SOURCE_DIR) / "analysis")) {
    if (e.path().extension() != ".sql") continue;
    ++files;
    std::string sql;  // without its comments
    std::stringstream lines(ReadText(e.path()));
    for (std::string line; std::getline(lines, line);) sql += line.substr(0, line.find("--")) + "\n";
    std::set<std::string> defined;
    const std::regex cte(R"((?:WITH|,)\s+(\w+)\s*(?:\([^)]*\))?\s+AS\s*\()", std::regex::icase);
    for (auto it = std::sregex_iterator(sql.begin(), sql.end(), cte); it != std::sregex_iterator(); ++it)
      defined.insert((*it)[1]);
    const std::regex source(R"(\b(?:FROM|JOIN)\s+(\w+))", std::regex::icase);
    for (auto it = std::sregex_iterator(sql.begin(), sql.end(), source); it != std::sregex_iterator(); ++it) {
      const std::string name = (*it)[1];
      EXPECT_TRUE(name.rfind("v_", 0) == 0 || name.rfind("pragma_", 0) == 0 || defined.count(name) ||
                  name.rfind("json_", 0) == 0)
          << e.path() << " reads " << name << ", which is not a view";
    }
  }
  EXPECT_GT(files, 10);
}

}  // namespace
}  // namespace tracer
