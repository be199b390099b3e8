// The baseline of the reflex benchmark (reflex_bench.cpp): a plain roscpp
// node that answers every bumper message with a drive command at once.
#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <sstar_msgs/BumperState.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "reflex_echo");
  ros::NodeHandle nh;
  ros::Publisher out = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
  ros::Subscriber in = nh.subscribe<sstar_msgs::BumperState>(
      "bumpers", 10,
      [&](const sstar_msgs::BumperState::ConstPtr& m) {
        geometry_msgs::Twist t;
        t.linear.x = m->any ? -0.2 : 0.0;
        out.publish(t);
      },
      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  ros::spin();
  return 0;
}
