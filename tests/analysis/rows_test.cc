// Reading query results by column name, with NULL kept honest.
#include "analysis/common/rows.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/check.h"

namespace tracer::analysis {
namespace {

QueryRows Sample() {
  QueryResult r;
  r.columns = {"n", "x", "name", "missing"};
  r.rows = {{SqlValue(std::int64_t{3}), SqlValue(0.5), SqlValue(std::string("a")), SqlValue()},
            {SqlValue(std::int64_t{4}), SqlValue(), SqlValue(std::string("b")), SqlValue()}};
  return QueryRows(std::move(r));
}

TEST(QueryRowsTest, ReadsByNameWhateverTheColumnOrder) {
  const QueryRows rows = Sample();
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].Int("n"), 3);
  EXPECT_DOUBLE_EQ(rows[0].Double("x"), 0.5);
  EXPECT_DOUBLE_EQ(rows[1].Double("n"), 4.0);  // an INTEGER reads as a number too
  EXPECT_EQ(rows[1].Text("name"), "b");
  int seen = 0;
  for (const QueryRows::Row r : rows) seen += static_cast<int>(r.Int("n"));
  EXPECT_EQ(seen, 7);
}

TEST(QueryRowsTest, NullIsNanForNumbersAndAbsentForOptionals) {
  const QueryRows rows = Sample();
  EXPECT_TRUE(std::isnan(rows[1].Double("x")));
  EXPECT_TRUE(rows[1].IsNull("x"));
  EXPECT_FALSE(rows[0].OptInt("missing").has_value());
  EXPECT_FALSE(rows[0].OptText("missing").has_value());
  EXPECT_THROW(rows[0].Int("missing"), InvariantError);   // NULL is not 0
  EXPECT_THROW(rows[0].Text("missing"), InvariantError);  // nor ""
}

TEST(QueryRowsTest, WrongTypesAndUnknownColumnsAreErrorsThatNameThem) {
  const QueryRows rows = Sample();
  EXPECT_THROW(rows[0].Int("x"), InvariantError);  // REAL is not INTEGER
  EXPECT_THROW(rows[0].Text("n"), InvariantError);
  EXPECT_THROW(rows[0].Double("name"), InvariantError);
  try {
    rows[0].Double("cbar_m");
    FAIL();
  } catch (const InvariantError& e) {
    EXPECT_NE(std::string(e.what()).find("no column 'cbar_m' (columns: n, x, name, missing)"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(rows.HasColumn("name"));
  EXPECT_FALSE(rows.HasColumn("cbar_m"));
}

}  // namespace
}  // namespace tracer::analysis
