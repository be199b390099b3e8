#include "sstar_mission/diagnostics.h"

#include <gtest/gtest.h>

namespace sstar::mission {
namespace {

// Section 3.1.5 as printed: `take snapshot()` has no ';' before `turn camera`.
TEST(Diagnostics, RendersFileLineColumnLineAndCaret) {
  SourceFile src("panorama.sstar",
                 "phase MAKE_PANORAMA {\n  raise mast(); take snapshot() turn camera (45);\n}\n");
  Diagnostics d(src);
  auto& e = d.error(Span{38, 53}, "expected ';' after 'take snapshot()'");
  Diagnostics::note(e, Span{20, 21}, "in the phase that starts here");
  EXPECT_EQ(d.errorCount(), 1u);
  EXPECT_EQ(d.rendered(),
            "panorama.sstar:2:17: error: expected ';' after 'take snapshot()'\n"
            "      raise mast(); take snapshot() turn camera (45);\n"
            "                    ^~~~~~~~~~~~~~~\n"
            "panorama.sstar:1:21: note: in the phase that starts here\n"
            "    phase MAKE_PANORAMA {\n"
            "                        ^\n");
}

TEST(Diagnostics, TooManyErrorsStopsStoringButCounts) {
  SourceFile src("m", "x");
  Diagnostics d(src, 3);
  for (int i = 0; i < 10; ++i) d.error(Span::at(0), "e" + std::to_string(i));
  EXPECT_EQ(d.errorCount(), 10u);
  ASSERT_EQ(d.all().size(), 4u);
  EXPECT_EQ(d.all().back().message, "too many errors (3); stopping here");
}

TEST(Diagnostics, CaretAtEndOfFileAndTabs) {
  SourceFile src("m", "start\n\tA(\n");
  Diagnostics d(src);
  d.error(Span{9, 10}, "expected ')'");
  EXPECT_EQ(d.rendered(), "m:2:4: error: expected ')'\n    \tA(\n    \t  ^\n");
}

// The line index: every line start, wherever the newlines are.
TEST(SourceFile, LinesAndColumns) {
  const SourceFile empty("e", "");
  EXPECT_EQ(empty.lineCol(0).line, 1u);
  EXPECT_EQ(empty.line(1), "");
  EXPECT_EQ(empty.line(2), "");
  const SourceFile one("o", "abc");
  EXPECT_EQ(one.lineCol(2).line, 1u);
  EXPECT_EQ(one.lineCol(2).column, 3u);
  EXPECT_EQ(one.line(1), "abc");
  const SourceFile src("s", "\nab\r\n\ncd\n");
  EXPECT_EQ(src.lineCol(0).line, 1u);
  EXPECT_EQ(src.lineCol(1).line, 2u);
  EXPECT_EQ(src.lineCol(2).column, 2u);
  EXPECT_EQ(src.lineCol(4).line, 2u);  // the '\n' ends line 2
  EXPECT_EQ(src.lineCol(5).line, 3u);
  EXPECT_EQ(src.lineCol(6).line, 4u);
  EXPECT_EQ(src.lineCol(9).line, 5u);  // after the last '\n': an empty line 5
  EXPECT_EQ(src.line(2), "ab");
  EXPECT_EQ(src.line(3), "");
  EXPECT_EQ(src.line(4), "cd");
  EXPECT_EQ(src.line(5), "");
  EXPECT_EQ(src.line(6), "");
}

TEST(DidYouMean, SuggestsCloseNamesOnly) {
  std::vector<std::string> names{"B_GoToTargetBehaviour", "B_TrackTargetBehaviour", "MIN_PROXIMITY",
                                 "W1"};
  EXPECT_EQ(didYouMean("B_GoToTargetBehavior", names), "B_GoToTargetBehaviour");
  EXPECT_EQ(didYouMean("MIN_PROXIMTIY", names), "MIN_PROXIMITY");  // transposition
  EXPECT_EQ(didYouMean("min_proximity", names), "MIN_PROXIMITY");  // case
  EXPECT_EQ(didYouMean("Wander", names), "");
  EXPECT_EQ(didYouMean("W2", names), "W1");
  EXPECT_EQ(didYouMean("", names), "");
}

}  // namespace
}  // namespace sstar::mission
