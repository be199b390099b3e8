// The reflex benchmark (make bench; launch_files/reflex_bench.launch): a
// bumper message published to the executive until the drive command it
// causes arrives back (Collide, triggered by CollisionSensor, contributes a
// back-off speed to Locomotor, which the cmd_vel binding publishes), against
// a plain roscpp echo node's round trip (reflex_echo.cpp), measured in the
// same run, interleaved, with the same message types and transport.
//
// The bench owns /clock (use_sim_time): between two presses it moves time on
// by 4 s in 0.1 s steps so that Collide finishes its manoeuvre and is armed
// again, without waiting for it in wall time. Latencies are wall time.
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sstar_msgs/BehaviourStatus.h>
#include <sstar_msgs/BumperState.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <vector>

namespace {

using Steady = std::chrono::steady_clock;

struct Probe {
  std::mutex lock;
  std::condition_variable cv;
  bool armed = false;
  Steady::time_point arrived;
  void onTwist(const geometry_msgs::Twist::ConstPtr& t) {
    std::lock_guard<std::mutex> l(lock);
    if (armed && t->linear.x < 0) {
      armed = false;
      arrived = Steady::now();
      cv.notify_all();
    }
  }
  /// Publishes a press and waits for the back-off command; its latency in ms (< 0: none).
  double roundTrip(ros::Publisher& bumpers, double timeout_s) {
    sstar_msgs::BumperState m;
    m.header.stamp = ros::Time::now();
    m.name = {"bumper_front"};
    m.pressed = {true};
    m.any = true;
    std::unique_lock<std::mutex> l(lock);
    armed = true;
    const auto sent = Steady::now();
    bumpers.publish(m);
    if (!cv.wait_for(l, std::chrono::duration<double>(timeout_s), [&] { return !armed; })) {
      armed = false;
      return -1;
    }
    return std::chrono::duration<double, std::milli>(arrived - sent).count();
  }
};

void release(ros::Publisher& bumpers) {
  sstar_msgs::BumperState m;
  m.header.stamp = ros::Time::now();
  m.name = {"bumper_front"};
  m.pressed = {false};
  m.any = false;
  bumpers.publish(m);
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(p * (v.size() - 1) + 0.5));
  return v[k];
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "reflex_bench");
  ros::NodeHandle nh, pnh("~");
  int samples = 200;
  pnh.param("samples", samples, 200);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  ros::Publisher clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ros::Time now(1000, 0);
  auto setClock = [&](ros::Time t) {
    rosgraph_msgs::Clock c;
    c.clock = t;
    clock.publish(c);
  };
  Probe exec_probe, echo_probe;
  ros::Publisher exec_bumpers = nh.advertise<sstar_msgs::BumperState>("rover/bumpers", 10);
  ros::Publisher echo_bumpers = nh.advertise<sstar_msgs::BumperState>("echo/bumpers", 10);
  ros::Subscriber exec_twist = nh.subscribe<geometry_msgs::Twist>(
      "rover/cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& t) { exec_probe.onTwist(t); }, ros::VoidConstPtr(),
      ros::TransportHints().tcpNoDelay());
  ros::Subscriber echo_twist = nh.subscribe<geometry_msgs::Twist>(
      "echo/cmd_vel", 100, [&](const geometry_msgs::Twist::ConstPtr& t) { echo_probe.onTwist(t); }, ros::VoidConstPtr(),
      ros::TransportHints().tcpNoDelay());
  std::atomic<uint8_t> collide_state{255};
  ros::Subscriber status = nh.subscribe<sstar_msgs::BehaviourStatus>(
      // The executive's own Collide (its instances are executive/<type>).
      "rover/status/executive/Collide", 10,
      [&](const sstar_msgs::BehaviourStatus::ConstPtr& s) { collide_state = s->state; });

  // Everyone connected, and Collide armed.
  const auto deadline = Steady::now() + std::chrono::seconds(60);
  while (ros::ok() && Steady::now() < deadline &&
         (exec_bumpers.getNumSubscribers() == 0 || echo_bumpers.getNumSubscribers() == 0 ||
          exec_twist.getNumPublishers() == 0 || echo_twist.getNumPublishers() == 0 ||
          collide_state != sstar_msgs::BehaviourStatus::ACTIVE)) {
    setClock(now);
    ros::WallDuration(0.05).sleep();
  }
  if (collide_state != sstar_msgs::BehaviourStatus::ACTIVE) {
    std::fprintf(stderr, "reflex_bench: the executive did not come up (Collide state %d)\n",
                 static_cast<int>(collide_state.load()));
    return 1;
  }
  std::vector<double> exec_ms, echo_ms;
  int misses = 0;
  for (int i = 0; i < samples + 10 && ros::ok(); ++i) {
    const double e = echo_probe.roundTrip(echo_bumpers, 2.0);
    release(echo_bumpers);
    const double x = exec_probe.roundTrip(exec_bumpers, 2.0);
    release(exec_bumpers);
    if (i >= 10) {  // the first ten warm up the connections
      if (e >= 0) echo_ms.push_back(e);
      if (x >= 0) {
        exec_ms.push_back(x);
      } else {
        ++misses;
      }
    }
    // Collide backs off and turns (at most 2.8 s), then is armed again.
    for (int k = 0; k < 40; ++k) {
      now += ros::Duration(0.1);
      setClock(now);
      ros::WallDuration(0.0005).sleep();
    }
    const auto until = Steady::now() + std::chrono::seconds(5);
    while (collide_state != sstar_msgs::BehaviourStatus::ACTIVE && Steady::now() < until) {
      now += ros::Duration(0.1);
      setClock(now);
      ros::WallDuration(0.002).sleep();
    }
  }
  const double e50 = percentile(echo_ms, 0.5), e99 = percentile(echo_ms, 0.99);
  const double x50 = percentile(exec_ms, 0.5), x99 = percentile(exec_ms, 0.99);
  std::printf("\nReflex through ROS: bumper message -> drive command (wall ms, %zu samples)\n",
              exec_ms.size());
  std::printf("  %-34s %8s %8s\n", "", "p50", "p99");
  std::printf("  %-34s %8.3f %8.3f\n", "roscpp echo node (baseline)", e50, e99);
  std::printf("  %-34s %8.3f %8.3f\n", "executive (Collide -> cmd_vel)", x50, x99);
  std::printf("  ratio executive / echo           %8.2f %8.2f\n", e50 > 0 ? x50 / e50 : 0,
              e99 > 0 ? x99 / e99 : 0);
  std::printf("  target: p50 <= 2x echo: %s; p99 <= 5 ms: %s; missed reflexes: %d\n",
              x50 <= 2 * e50 ? "PASS" : "FAIL", x99 <= 5.0 ? "PASS" : "FAIL", misses);
  return 0;
}
