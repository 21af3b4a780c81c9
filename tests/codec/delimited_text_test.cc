// The tolerant delimited-text reader: separators, decimal commas, BOM, quotes, units in the
// header or a units row, comments, and errors that name the line and column.
#include "server/codec/delimited_text.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace hevcal::codec {
namespace {

using ::testing::HasSubstr;

std::vector<double> Col(const DelimitedTable& t, const std::string& name) {
  const int c = t.Find(name);
  EXPECT_GE(c, 0) << name;
  if (c < 0) return {};
  auto v = t.Numbers(static_cast<size_t>(c));
  EXPECT_TRUE(v.ok()) << v.status().ToString();
  return v.ok() ? **v : std::vector<double>{};
}

TEST(DelimitedText, CommaSeparatedWithUnitsInBracketsAndParentheses) {
  auto t = ParseDelimitedText("time [s],speed (km/h),Gear\n0,0,1\n0.1,1.5,1\n");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->separator, ',');
  EXPECT_EQ(t->header_line, 1);
  ASSERT_EQ(t->columns.size(), 3u);
  EXPECT_EQ(t->columns[0].name, "time");
  EXPECT_EQ(t->columns[0].unit, "s");
  EXPECT_EQ(t->columns[1].name, "speed");
  EXPECT_EQ(t->columns[1].unit, "km/h");
  EXPECT_EQ(t->columns[2].unit, "");
  EXPECT_EQ(Col(*t, "speed"), (std::vector<double>{0, 1.5}));
  EXPECT_EQ(Col(*t, "speed (km/h)"), (std::vector<double>{0, 1.5}));  // the header as written
  EXPECT_EQ(t->row_lines, (std::vector<int>{2, 3}));
}

TEST(DelimitedText, SemicolonsWithDecimalCommasBomAndCrlf) {
  auto t = ParseDelimitedText("\xef\xbb\xbfZeit [s];Geschwindigkeit [km/h]\r\n0;0\r\n0,5;12,25\r\n1;-3,5e1\r\n");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->separator, ';');
  EXPECT_TRUE(t->decimal_comma);
  EXPECT_EQ(t->columns[0].name, "Zeit");  // no BOM in the first name
  EXPECT_EQ(Col(*t, "zeit"), (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(Col(*t, "Geschwindigkeit"), (std::vector<double>{0, 12.25, -35}));
}

TEST(DelimitedText, TabsWithAUnitsRowTitleLinesCommentsAndBlankLines) {
  const std::string text =
      "Chassis dyno export, cell 2\n"
      "# step_s: 0.1\n"
      "\n"
      "t\tVehSpd\tSOC\tMode\n"
      "s\tkm/h\t[%]\t\n"
      "0\t0\t35,0\tstop\n"
      "\t\t\t\n"
      "0.1\t0.4\t34.99\tev\n";
  auto t = ParseDelimitedText(text);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->separator, '\t');
  EXPECT_EQ(t->header_line, 4);
  EXPECT_EQ(t->units_line, 5);
  EXPECT_EQ(t->columns[0].unit, "s");
  EXPECT_EQ(t->columns[1].unit, "km/h");
  EXPECT_EQ(t->columns[2].unit, "%");
  EXPECT_EQ(t->comments, (std::vector<std::string>{"step_s: 0.1"}));
  EXPECT_EQ(Col(*t, "SOC"), (std::vector<double>{35.0, 34.99}));
  EXPECT_EQ(t->row_lines, (std::vector<int>{6, 8}));
  // A text column is no error until its numbers are asked for.
  auto mode = t->Numbers(3);
  EXPECT_EQ(mode.status().message(), "line 6, Mode: not a number ('stop')");
}

TEST(DelimitedText, QuotedFieldsKeepSeparatorsQuotesAndLineBreaks) {
  auto t = ParseDelimitedText("\"time, s\",\"speed \"\"actual\"\" [m/s]\",note\n0,1,\"a, b\"\n1,2,\"two\nlines\"\n2,3,x\n");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->columns[0].name, "time");
  EXPECT_EQ(t->columns[0].unit, "s");
  EXPECT_EQ(t->columns[1].name, "speed \"actual\"");
  EXPECT_EQ(t->columns[1].unit, "m/s");
  EXPECT_EQ(Col(*t, "time"), (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(t->row_lines, (std::vector<int>{2, 3, 5}));
}

TEST(DelimitedText, ShortRowsHaveMissingCellsAndEmptyCellsAreNaN) {
  auto t = ParseDelimitedText("a,b,c\n1,2,3\n4,,\n5\n7,8,9,,\n");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  const auto b = Col(*t, "b");
  ASSERT_EQ(b.size(), 4u);
  EXPECT_EQ(b[0], 2);
  EXPECT_TRUE(std::isnan(b[1]));
  EXPECT_TRUE(std::isnan(b[2]));
  EXPECT_EQ(b[3], 8);
}

TEST(DelimitedText, ErrorsNameTheLineAndColumn) {
  EXPECT_EQ(ParseDelimitedText("a,b\n1,2\n3,4,5\n").status().message(), "line 3: 3 cells, the header (line 1) has 2");
  EXPECT_EQ(ParseDelimitedText("1,2\n3,4\n").status().message(),
            "line 1: the first line holds numbers; a header line naming the columns must come first");
  EXPECT_EQ(ParseDelimitedText("a,b\nx,y\n").status().message(), "line 2: no line of numbers follows the header");
  EXPECT_EQ(ParseDelimitedText("").status().message(), "line 1: no header line and no data (the file is empty)");
  EXPECT_EQ(ParseDelimitedText("a,b\n1,\"2\n").status().message(), "line 2: a quote is never closed");
  EXPECT_THAT(ParseDelimitedText(std::string("\xff\xfe" "a\0,\0b\0", 8)).status().message(), HasSubstr("UTF-16"));
  auto t = ParseDelimitedText("time;speed\n0;1\n1;1,2.5\n");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->Numbers(1).status().message(), "line 3, speed: not a number ('1,2.5')");
}

TEST(DelimitedText, RefusesTablesMuchLargerThanTheirText) {
  std::string wide = "c0";
  for (int i = 1; i < 3000; ++i) wide += ",c" + std::to_string(i);
  wide += "\n";
  for (int r = 0; r < 2000; ++r) wide += "1\n";
  EXPECT_THAT(ParseDelimitedText(wide).status().message(), HasSubstr("far more cells than the text holds"));
  DelimitedOptions narrow;
  narrow.max_columns = 10;
  EXPECT_THAT(ParseDelimitedText(wide, narrow).status().message(), HasSubstr("3000 columns (at most 10)"));
}

TEST(DelimitedText, HeaderUnitForms) {
  EXPECT_EQ(SplitHeaderUnit("speed [km/h]").unit, "km/h");
  EXPECT_EQ(SplitHeaderUnit("speed (km/h)").name, "speed");
  EXPECT_EQ(SplitHeaderUnit("v / km/h").unit, "km/h");
  EXPECT_EQ(SplitHeaderUnit("Target Speed, mph").unit, "mph");
  EXPECT_EQ(SplitHeaderUnit("Speed, filtered").unit, "");
  EXPECT_EQ(SplitHeaderUnit("speed_kph").name, "speed_kph");
  EXPECT_TRUE(std::isnan(*ParseNumberCell("", true)));
  EXPECT_TRUE(std::isnan(*ParseNumberCell("NaN", true)));
  EXPECT_EQ(*ParseNumberCell("+1e3", false), 1000);
  EXPECT_FALSE(ParseNumberCell("1,5", false));
  EXPECT_EQ(*ParseNumberCell("1,5", true), 1.5);
  EXPECT_FALSE(ParseNumberCell("1.2.3", true));
  EXPECT_FALSE(ParseNumberCell("12 km", true));
}

}  // namespace
}  // namespace hevcal::codec
