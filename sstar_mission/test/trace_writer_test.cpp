// The trace's JSON Lines (docs/trace.md): every kind of line, contiguous
// sequence numbers, strings escaped whatever they hold, numbers that JSON
// can read.
#include "sstar_mission/trace_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace sstar::mission {
namespace {

TraceRecord transition(int64_t ms, const std::string& inst, const std::string& behaviour, BehaviourState from,
                       BehaviourState to, uint32_t inhibitions = 0) {
  TraceRecord r;
  r.kind = TraceEvent::Kind::Transition;
  r.time = std::chrono::milliseconds(ms);
  r.instance = inst;
  r.behaviour = behaviour;
  r.from = from;
  r.to = to;
  r.inhibitions = inhibitions;
  return r;
}

TEST(TraceWriter, EveryKindOfLine) {
  std::ostringstream out;
  TraceWriter w(out);
  w.mission(Time(0), 1, "tracking", "running", "");
  w.transition(transition(3350, "W1/B1", "GoToTarget", BehaviourState::Running, BehaviourState::Inhibited, 1), 1);
  ExceptionRecord e;
  e.seq = 1;
  e.stamp = std::chrono::milliseconds(4100);
  e.kind = ExceptionKind::PredicateFailed;
  e.source = "W1";
  e.what = "MIN_PROXIMITY>=10.0";
  e.values = {{"MIN_PROXIMITY", Value(0.42)}, {"ok", Value(false)}, {"n", Value(int64_t{3})}};
  w.exception(e, 1);
  EXPECT_EQ(out.str(),
            "{\"seq\":1,\"t\":0.0,\"event\":\"mission\",\"mission_id\":1,\"name\":\"tracking\",\"state\":\"running\","
            "\"message\":\"\"}\n"
            "{\"seq\":2,\"t\":3.35,\"event\":\"transition\",\"mission_id\":1,\"instance\":\"W1/B1\","
            "\"behaviour\":\"GoToTarget\",\"from\":\"running\",\"to\":\"inhibited\",\"inhibitions\":1}\n"
            "{\"seq\":3,\"t\":4.1,\"event\":\"exception\",\"mission_id\":1,\"exception_seq\":1,"
            "\"kind\":\"predicate-failed\",\"source\":\"W1\",\"what\":\"MIN_PROXIMITY>=10.0\","
            "\"values\":{\"MIN_PROXIMITY\":0.41999999999999998,\"ok\":false,\"n\":3}}\n");
  EXPECT_EQ(w.lastSeq(), 3u);
}

TEST(TraceWriter, ExceptionsFromTheNetworkTrace) {
  std::ostringstream out;
  TraceWriter w(out);
  TraceRecord r;
  r.kind = TraceEvent::Kind::Exception;
  r.exception.seq = 7;
  r.exception.stamp = std::chrono::nanoseconds(1);
  r.exception.kind = ExceptionKind::BehaviourFailed;
  r.exception.source = "B";
  w.transition(r, 0);
  EXPECT_EQ(out.str(),
            "{\"seq\":1,\"t\":0.000000001,\"event\":\"exception\",\"mission_id\":0,\"exception_seq\":7,"
            "\"kind\":\"behaviour-failed\",\"source\":\"B\",\"what\":\"\",\"values\":{}}\n");
}

TEST(TraceWriter, StringsAreEscapedAndNonFiniteNumbersAreNull) {
  std::ostringstream out;
  TraceWriter w(out);
  w.mission(Time(0), 2, "a \"quoted\"\nname\\ \x01 \xff", "rejected", "caf\xc3\xa9");
  ExceptionRecord e;
  e.values = {{"x", Value(std::nan(""))}, {"y", Value(-INFINITY)}, {"s", Value("t\tab")}};
  w.exception(e, 2);
  const std::string s = out.str();
  EXPECT_NE(s.find("\"name\":\"a \\\"quoted\\\"\\nname\\\\ \\u0001 \\ufffd\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"message\":\"caf\xc3\xa9\""), std::string::npos) << s;
  EXPECT_NE(s.find("\"values\":{\"x\":null,\"y\":null,\"s\":\"t\\tab\"}"), std::string::npos) << s;
  // One line per event, whatever the strings held.
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 2);
}

TEST(TraceWriter, SequenceIsContiguous) {
  std::ostringstream out;
  TraceWriter w(out);
  for (int i = 0; i < 1000; ++i)
    w.transition(transition(i, "B", "Go", BehaviourState::Active, BehaviourState::Running), 1);
  std::istringstream in(out.str());
  std::string line;
  uint64_t expected = 1;
  while (std::getline(in, line)) {
    ASSERT_EQ(line.rfind("{\"seq\":" + std::to_string(expected) + ",", 0), 0u) << line;
    ++expected;
  }
  EXPECT_EQ(expected, 1001u);
  EXPECT_NE(out.str().find("\"t\":0.999,"), std::string::npos);
  EXPECT_NE(out.str().find("\"t\":0.001,"), std::string::npos);
}

}  // namespace
}  // namespace sstar::mission
