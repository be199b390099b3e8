// Checks the generated C++ types of sstar_msgs: the constants have the
// documented values, the wire layout is the documented one, and a round trip
// through ros::serialization preserves every field.

#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <cstdint>
#include <string>
#include <vector>

#include <sstar_msgs/BehaviourStatus.h>
#include <sstar_msgs/BehaviourStatusArray.h>
#include <sstar_msgs/BumperState.h>
#include <sstar_msgs/Diagnostic.h>
#include <sstar_msgs/EstimateLocomotorCommand.h>
#include <sstar_msgs/EstimateMastCommand.h>
#include <sstar_msgs/ExceptionRecord.h>
#include <sstar_msgs/ExecuteMissionAction.h>
#include <sstar_msgs/ExecuteMissionFeedback.h>
#include <sstar_msgs/ExecuteMissionGoal.h>
#include <sstar_msgs/ExecuteMissionResult.h>
#include <sstar_msgs/Field.h>
#include <sstar_msgs/LocomotorCommand.h>
#include <sstar_msgs/LocomotorStatus.h>
#include <sstar_msgs/MastCommand.h>
#include <sstar_msgs/MastStatus.h>
#include <sstar_msgs/MissionStatus.h>
#include <sstar_msgs/RepresentationState.h>
#include <sstar_msgs/RepresentationStateArray.h>
#include <sstar_msgs/TraceEvent.h>

namespace {

namespace ser = ros::serialization;

// Serializes `in` into a buffer of exactly serializationLength() bytes and
// deserializes it back. Fails the test if either stream is not used up.
template <typename M>
M roundTrip(const M& in) {
  const uint32_t length = ser::serializationLength(in);
  std::vector<uint8_t> buffer(length);
  ser::OStream out(buffer.data(), length);
  ser::serialize(out, in);
  EXPECT_EQ(out.getLength(), 0u) << "serialize() did not fill the buffer";

  M result;
  ser::IStream is(buffer.data(), length);
  ser::deserialize(is, result);
  EXPECT_EQ(is.getLength(), 0u) << "deserialize() did not consume the buffer";
  return result;
}

template <typename M>
std::vector<uint8_t> serialized(const M& in) {
  const uint32_t length = ser::serializationLength(in);
  std::vector<uint8_t> buffer(length);
  ser::OStream out(buffer.data(), length);
  ser::serialize(out, in);
  return buffer;
}

sstar_msgs::Field makeField(const std::string& name, uint8_t kind) {
  sstar_msgs::Field f;
  f.name = name;
  f.kind = kind;
  return f;
}

}  // namespace

TEST(Constants, Field) {
  EXPECT_EQ(int(sstar_msgs::Field::BOOL), 0);
  EXPECT_EQ(int(sstar_msgs::Field::INT), 1);
  EXPECT_EQ(int(sstar_msgs::Field::DOUBLE), 2);
  EXPECT_EQ(int(sstar_msgs::Field::STRING), 3);
}

TEST(Constants, BehaviourStatus) {
  using S = sstar_msgs::BehaviourStatus;
  EXPECT_EQ(int(S::DORMANT), 0);
  EXPECT_EQ(int(S::ACTIVE), 1);
  EXPECT_EQ(int(S::RUNNING), 2);
  EXPECT_EQ(int(S::SUCCEEDED), 3);
  EXPECT_EQ(int(S::FAILED), 4);
  EXPECT_EQ(int(S::INHIBITED), 5);
}

TEST(Constants, ExceptionRecord) {
  using E = sstar_msgs::ExceptionRecord;
  EXPECT_EQ(int(E::TEMPORAL_VIOLATION), 0);
  EXPECT_EQ(int(E::PREDICATE_FAILED), 1);
  EXPECT_EQ(int(E::BEHAVIOUR_FAILED), 2);
  EXPECT_EQ(int(E::RUNTIME_ERROR), 3);
}

TEST(Constants, Diagnostic) {
  using D = sstar_msgs::Diagnostic;
  EXPECT_EQ(int(D::ERROR), 0);
  EXPECT_EQ(int(D::WARNING), 1);
  EXPECT_EQ(int(D::NOTE), 2);
}

TEST(Constants, MissionStatus) {
  using M = sstar_msgs::MissionStatus;
  EXPECT_EQ(int(M::IDLE), 0);
  EXPECT_EQ(int(M::COMPILING), 1);
  EXPECT_EQ(int(M::REJECTED), 2);
  EXPECT_EQ(int(M::RUNNING), 3);
  EXPECT_EQ(int(M::SUCCEEDED), 4);
  EXPECT_EQ(int(M::FAILED), 5);
  EXPECT_EQ(int(M::ABORTED), 6);
  EXPECT_EQ(int(M::PREEMPTED), 7);
}

TEST(Constants, LocomotorCommand) {
  using L = sstar_msgs::LocomotorCommand;
  EXPECT_EQ(int(L::STOP), 0);
  EXPECT_EQ(int(L::WHEEL_SPEEDS), 1);
  EXPECT_EQ(int(L::VELOCITY), 2);
  EXPECT_EQ(int(L::MOVE_DISTANCE), 3);
  EXPECT_EQ(int(L::TURN_ANGLE), 4);
}

TEST(Constants, MastCommand) {
  using M = sstar_msgs::MastCommand;
  EXPECT_EQ(int(M::ABSOLUTE), 0);
  EXPECT_EQ(int(M::RELATIVE), 1);
  EXPECT_EQ(int(M::HEIGHT), 1);
  EXPECT_EQ(int(M::ROLL), 2);
  EXPECT_EQ(int(M::PITCH), 4);
  EXPECT_EQ(int(M::YAW), 8);
  EXPECT_EQ(int(M::ALL), 15);
  EXPECT_EQ(int(M::HEIGHT | M::ROLL | M::PITCH | M::YAW), int(M::ALL));
}

// The command outcome values are shared by the locomotor and mast status.
TEST(Constants, CommandOutcome) {
  using L = sstar_msgs::LocomotorStatus;
  using M = sstar_msgs::MastStatus;
  EXPECT_EQ(int(L::IDLE), 0);
  EXPECT_EQ(int(L::RUNNING), 1);
  EXPECT_EQ(int(L::SUCCEEDED), 2);
  EXPECT_EQ(int(L::ABORTED), 3);
  EXPECT_EQ(int(L::REFUSED), 4);
  EXPECT_EQ(int(M::IDLE), int(L::IDLE));
  EXPECT_EQ(int(M::RUNNING), int(L::RUNNING));
  EXPECT_EQ(int(M::SUCCEEDED), int(L::SUCCEEDED));
  EXPECT_EQ(int(M::ABORTED), int(L::ABORTED));
  EXPECT_EQ(int(M::REFUSED), int(L::REFUSED));
}

TEST(Defaults, ZeroInitialised) {
  const sstar_msgs::BehaviourStatus s;
  EXPECT_EQ(int(s.state), int(sstar_msgs::BehaviourStatus::DORMANT));
  EXPECT_EQ(int(s.lifecycle), int(sstar_msgs::BehaviourStatus::DORMANT));
  EXPECT_EQ(s.inhibitions, 0u);
  EXPECT_FALSE(s.stopped);
  EXPECT_TRUE(s.start_time.isZero());
  EXPECT_TRUE(s.end_time.isZero());

  const sstar_msgs::MissionStatus m;
  EXPECT_EQ(int(m.state), int(sstar_msgs::MissionStatus::IDLE));
  EXPECT_EQ(m.progress, 0.0f);
  EXPECT_TRUE(m.diagnostics.empty());

  const sstar_msgs::LocomotorCommand c;
  EXPECT_EQ(int(c.mode), int(sstar_msgs::LocomotorCommand::STOP));
}

TEST(Traits, DataTypes) {
  namespace mt = ros::message_traits;
  EXPECT_STREQ(mt::DataType<sstar_msgs::Field>::value(), "sstar_msgs/Field");
  EXPECT_STREQ(mt::DataType<sstar_msgs::RepresentationState>::value(),
               "sstar_msgs/RepresentationState");
  EXPECT_STREQ(mt::DataType<sstar_msgs::ExecuteMissionGoal>::value(),
               "sstar_msgs/ExecuteMissionGoal");
  EXPECT_STREQ(mt::DataType<sstar_msgs::ExecuteMissionAction>::value(),
               "sstar_msgs/ExecuteMissionAction");
  // Messages with a header are recognised as such (needed by tools and
  // message filters that read the stamp).
  // (Copied into bools first: the traits' static members have no
  // out-of-line definition, so binding them to a reference fails to link at -O0.)
  const bool mission_status = mt::HasHeader<sstar_msgs::MissionStatus>::value;
  const bool locomotor_command = mt::HasHeader<sstar_msgs::LocomotorCommand>::value;
  const bool status_array = mt::HasHeader<sstar_msgs::BehaviourStatusArray>::value;
  const bool field = mt::HasHeader<sstar_msgs::Field>::value;
  EXPECT_TRUE(mission_status);
  EXPECT_TRUE(locomotor_command);
  EXPECT_TRUE(status_array);
  EXPECT_FALSE(field);
}

// The wire layout follows the documented field order: an empty Field is
// name (uint32 length) + kind (1) + boolean (1) + integer (8) + number (8) +
// text (uint32 length), little endian.
TEST(Layout, Field) {
  sstar_msgs::Field f = makeField("", sstar_msgs::Field::INT);
  f.integer = 0x0102030405060708LL;
  const std::vector<uint8_t> bytes = serialized(f);
  ASSERT_EQ(bytes.size(), 26u);
  EXPECT_EQ(bytes[4], sstar_msgs::Field::INT);  // kind
  EXPECT_EQ(bytes[5], 0u);                      // boolean
  EXPECT_EQ(bytes[6], 0x08u);                   // integer, least significant byte first
  EXPECT_EQ(bytes[13], 0x01u);
}

TEST(RoundTrip, RepresentationState) {
  sstar_msgs::RepresentationState in;
  in.name = "target";
  in.type = "Position";
  in.version = 42;
  in.stamp = ros::Time(1234, 567890);
  in.writer = "GoTo#1";

  sstar_msgs::Field visible = makeField("visible", sstar_msgs::Field::BOOL);
  visible.boolean = true;
  sstar_msgs::Field count = makeField("count", sstar_msgs::Field::INT);
  count.integer = -9000000000LL;  // needs more than 32 bits
  sstar_msgs::Field x = makeField("x", sstar_msgs::Field::DOUBLE);
  x.number = -1.25e-3;
  sstar_msgs::Field label = makeField("label", sstar_msgs::Field::STRING);
  label.text = "rock \"A\"\nwith a newline";
  in.fields = {visible, count, x, label};

  const sstar_msgs::RepresentationState out = roundTrip(in);
  EXPECT_EQ(out.name, "target");
  EXPECT_EQ(out.type, "Position");
  EXPECT_EQ(out.version, 42u);
  EXPECT_EQ(out.stamp, ros::Time(1234, 567890));
  EXPECT_EQ(out.writer, "GoTo#1");
  ASSERT_EQ(out.fields.size(), 4u);
  EXPECT_EQ(int(out.fields[0].kind), int(sstar_msgs::Field::BOOL));
  EXPECT_TRUE(out.fields[0].boolean);
  EXPECT_EQ(out.fields[1].name, "count");
  EXPECT_EQ(out.fields[1].integer, -9000000000LL);
  EXPECT_EQ(out.fields[2].number, -1.25e-3);
  EXPECT_EQ(out.fields[3].text, "rock \"A\"\nwith a newline");
  EXPECT_EQ(out, in);

  // In an array with a header.
  sstar_msgs::RepresentationStateArray array;
  array.header.seq = 7;
  array.header.stamp = ros::Time(10, 20);
  array.representations = {in, in};
  array.representations[1].name = "home";
  const sstar_msgs::RepresentationStateArray array_out = roundTrip(array);
  EXPECT_EQ(array_out, array);
  EXPECT_EQ(array_out.representations[1].name, "home");
}

TEST(RoundTrip, LocomotorCommand) {
  sstar_msgs::LocomotorCommand in;
  in.header.stamp = ros::Time(5, 6);
  in.header.frame_id = "base_link";
  in.mode = sstar_msgs::LocomotorCommand::MOVE_DISTANCE;
  in.left_wheel = 1.5;
  in.right_wheel = -1.5;
  in.linear = 0.3;
  in.angular = -0.7;
  in.distance = -2.5;
  in.angle = 3.14159;
  in.blocking = true;
  in.id = 4000000000u;  // needs all 32 bits

  const sstar_msgs::LocomotorCommand out = roundTrip(in);
  EXPECT_EQ(out.header.frame_id, "base_link");
  EXPECT_EQ(out.header.stamp, ros::Time(5, 6));
  EXPECT_EQ(int(out.mode), int(sstar_msgs::LocomotorCommand::MOVE_DISTANCE));
  EXPECT_EQ(out.left_wheel, 1.5);
  EXPECT_EQ(out.right_wheel, -1.5);
  EXPECT_EQ(out.linear, 0.3);
  EXPECT_EQ(out.angular, -0.7);
  EXPECT_EQ(out.distance, -2.5);
  EXPECT_EQ(out.angle, 3.14159);
  EXPECT_TRUE(out.blocking);
  EXPECT_EQ(out.id, 4000000000u);
  EXPECT_EQ(out, in);

  sstar_msgs::LocomotorCommand other = in;
  other.blocking = false;
  EXPECT_NE(other, in);
}

TEST(RoundTrip, ExecuteMissionGoal) {
  sstar_msgs::ExecuteMissionGoal in;
  in.name = "patrol";
  in.text = "mission patrol {\n  GoTo(x = 1.0, y = 2.0);\n}\n";
  in.file = "missions/patrol.sstar";
  in.keep_pseudo_behaviours = true;

  const sstar_msgs::ExecuteMissionGoal out = roundTrip(in);
  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.text, in.text);
  EXPECT_EQ(out.file, in.file);
  EXPECT_TRUE(out.keep_pseudo_behaviours);
  EXPECT_EQ(out, in);

  // Also wrapped in the actionlib goal message.
  sstar_msgs::ExecuteMissionActionGoal wrapped;
  wrapped.goal_id.id = "goal-1";
  wrapped.goal = in;
  const sstar_msgs::ExecuteMissionActionGoal wrapped_out = roundTrip(wrapped);
  EXPECT_EQ(wrapped_out.goal_id.id, "goal-1");
  EXPECT_EQ(wrapped_out.goal, in);
}

TEST(RoundTrip, ExecuteMissionResult) {
  sstar_msgs::Diagnostic diag;
  diag.severity = sstar_msgs::Diagnostic::ERROR;
  diag.file = "m.sstar";
  diag.line = 3;
  diag.column = 14;
  diag.message = "unknown behaviour 'Goto'";
  diag.source_line = "  Goto(x = 1);";

  sstar_msgs::ExceptionRecord ex;
  ex.seq = 1;
  ex.stamp = ros::Time(99, 1);
  ex.kind = sstar_msgs::ExceptionRecord::PREDICATE_FAILED;
  ex.source = "while#1";
  ex.what = "battery.level > 0.2";
  sstar_msgs::Field level = makeField("battery.level", sstar_msgs::Field::DOUBLE);
  level.number = 0.15;
  ex.values.push_back(level);

  sstar_msgs::ExecuteMissionResult in;
  in.outcome = sstar_msgs::MissionStatus::FAILED;
  in.status.mission = "patrol";
  in.status.mission_id = 3;
  in.status.state = sstar_msgs::MissionStatus::FAILED;
  in.status.diagnostics.push_back(diag);
  in.status.progress = 0.5f;
  in.status.instances_total = 4;
  in.status.instances_ended = 2;
  in.status.running = {"GoTo#1", "Look#2"};
  in.status.exceptions = 1;
  in.exceptions.push_back(ex);

  const sstar_msgs::ExecuteMissionResult out = roundTrip(in);
  EXPECT_EQ(out, in);
  ASSERT_EQ(out.exceptions.size(), 1u);
  ASSERT_EQ(out.exceptions[0].values.size(), 1u);
  EXPECT_EQ(out.exceptions[0].values[0].number, 0.15);
  ASSERT_EQ(out.status.diagnostics.size(), 1u);
  EXPECT_EQ(out.status.diagnostics[0].column, 14u);
  EXPECT_EQ(out.status.running[1], "Look#2");
}

TEST(RoundTrip, StatusAndTrace) {
  sstar_msgs::BehaviourStatus s;
  s.instance = "GoTo#1";
  s.behaviour = "GoTo";
  s.state = sstar_msgs::BehaviourStatus::INHIBITED;
  s.lifecycle = sstar_msgs::BehaviourStatus::RUNNING;
  s.inhibitions = 2;
  s.stopped = false;
  s.start_time = ros::Time(1, 0);
  s.cycles = 1ull << 40;
  s.version = 9;
  sstar_msgs::BehaviourStatusArray array;
  array.statuses = {s};
  EXPECT_EQ(roundTrip(array), array);

  sstar_msgs::TraceEvent e;
  e.seq = 12;
  e.stamp = ros::Time(2, 3);
  e.instance = "GoTo#1";
  e.from_state = sstar_msgs::BehaviourStatus::RUNNING;
  e.to_state = sstar_msgs::BehaviourStatus::INHIBITED;
  e.inhibitions = 1;
  e.note = "inhibited by Avoid#3";
  EXPECT_EQ(roundTrip(e), e);

  sstar_msgs::MastCommand mast;
  mast.mode = sstar_msgs::MastCommand::RELATIVE;
  mast.joints = sstar_msgs::MastCommand::PITCH | sstar_msgs::MastCommand::YAW;
  mast.pitch = 0.2;
  mast.yaw = -0.4;
  mast.id = 5;
  EXPECT_EQ(roundTrip(mast), mast);

  sstar_msgs::LocomotorStatus ls;
  ls.command_id = 5;
  ls.busy = true;
  ls.estimate = 4.0;
  ls.time_left = 1.5;
  ls.left_wheel = 2.0;
  ls.right_wheel = 2.1;
  ls.state = sstar_msgs::LocomotorStatus::RUNNING;
  ls.message = "speed clamped to 0.5 m/s";
  EXPECT_EQ(roundTrip(ls), ls);

  sstar_msgs::MastStatus ms;
  ms.command_id = 9;
  ms.busy = true;
  ms.height = 0.3;
  ms.yaw = 0.7;
  ms.state = sstar_msgs::MastStatus::REFUSED;
  ms.message = "blocking command running";
  EXPECT_EQ(roundTrip(ms), ms);

  sstar_msgs::BumperState bs;
  bs.name = {"bumper_front", "bumper_rear"};
  bs.pressed = {true, false};
  bs.any = true;
  EXPECT_EQ(roundTrip(bs), bs);

  sstar_msgs::EstimateLocomotorCommand::Request er;
  er.command.mode = sstar_msgs::LocomotorCommand::MOVE_DISTANCE;
  er.command.distance = 2.0;
  EXPECT_EQ(roundTrip(er), er);
  sstar_msgs::EstimateMastCommand::Response mr;
  mr.accepted = true;
  mr.estimate = 3.5;
  EXPECT_EQ(roundTrip(mr), mr);

  sstar_msgs::ExecuteMissionFeedback fb;
  fb.progress = 0.25f;
  fb.running = {"GoTo#1"};
  fb.exceptions = 0;
  fb.status.state = sstar_msgs::MissionStatus::RUNNING;
  EXPECT_EQ(roundTrip(fb), fb);
}

// A truncated buffer is detected instead of being read past its end.
TEST(RoundTrip, TruncatedBufferThrows) {
  sstar_msgs::RepresentationState in;
  in.name = "target";
  in.fields.push_back(makeField("x", sstar_msgs::Field::DOUBLE));
  std::vector<uint8_t> bytes = serialized(in);
  ASSERT_GT(bytes.size(), 4u);
  sstar_msgs::RepresentationState out;
  ser::IStream is(bytes.data(), static_cast<uint32_t>(bytes.size() - 4));
  EXPECT_THROW(ser::deserialize(is, out), ros::serialization::StreamOverrunException);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
