# The status of the rover's camera mast: the command being executed.
# The joint positions themselves are in sensor_msgs/JointState (joint_states).
#
# Published by the rover or its simulator (sstar_sim), read by the mast
# behaviours of the executive (sstar_mission).

Header header          # stamp: time of the measurement
uint32 command_id      # id of the current (or last) MastCommand
bool busy              # true while the mast is moving to a commanded target
float64 estimate       # s, estimated total duration of the current command (0 = none)
float64 time_left      # s, estimated time until the current command completes (0 = done)
float64 height         # m, mast height now
float64 roll           # rad, camera roll now
float64 pitch          # rad, camera pitch now, positive = looking down
float64 yaw            # rad, camera yaw now, positive = counter-clockwise

# What became of the current (or last) command (same values as LocomotorStatus).
uint8 IDLE=0
uint8 RUNNING=1
uint8 SUCCEEDED=2
uint8 ABORTED=3
uint8 REFUSED=4
uint8 state
string message         # why the last command was refused or clamped ("" = nothing to say)
