#include "model/io/table.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace yawlab {
namespace {

Table TwoRuns() {
  Table t(
      {{"name", Align::kLeft, 6, 2}, {"value", Align::kRight, 7}, {"note", Align::kLeft, 0, 2}});
  t.Row({"a", "1.5", "ok"});
  t.Row({"longer_name", "-0.25", ""});
  return t;
}

TEST(Table, TextPadsEachCellToItsColumnAndLetsALongerCellOverflow) {
  // Widths and gaps as printf's "  %-6s %7s  %s\n" would lay them out.
  EXPECT_EQ(TwoRuns().Text(),
            "  name     value  note\n"
            "  a          1.5  ok\n"
            "  longer_name   -0.25  \n");
}

TEST(Table, MarkdownMarksRightAlignedColumnsInItsRule) {
  EXPECT_EQ(TwoRuns().Markdown(),
            "| name | value | note |\n"
            "|---|---:|---|\n"
            "| a | 1.5 | ok |\n"
            "| longer_name | -0.25 |  |\n");
}

TEST(Table, CsvJoinsTitlesAndCellsWithCommas) {
  EXPECT_EQ(TwoRuns().Csv(), "name,value,note\na,1.5,ok\nlonger_name,-0.25,\n");
}

TEST(Table, ARowWithTheWrongNumberOfCellsIsRefused) {
  Table t({{"a"}, {"b"}});
  EXPECT_THROW(t.Row({"1"}), std::logic_error);
  EXPECT_THROW(t.Row({"1", "2", "3"}), std::logic_error);
  EXPECT_TRUE(t.empty());
  EXPECT_EQ(t.Markdown(), "| a | b |\n|---|---|\n");
}

}  // namespace
}  // namespace yawlab
