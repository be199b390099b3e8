# The status of the rover's locomotion: the command being executed and the
# measured wheel speeds.
#
# Published by the rover or its simulator (sstar_sim), read by the locomotion
# behaviours of the executive (sstar_mission).

Header header          # stamp: time of the measurement; frame_id: base frame
uint32 command_id      # id of the current (or last) LocomotorCommand
bool busy              # true while a command is being executed
float64 estimate       # s, estimated total duration of the current command (0 = none or open-ended)
float64 time_left      # s, estimated time until the current command completes (0 = done)
float64 left_wheel     # rad/s, measured left wheel angular speed
float64 right_wheel    # rad/s, measured right wheel angular speed

# What became of the current (or last) command.
uint8 IDLE=0           # no command yet, or stopped
uint8 RUNNING=1        # being executed (busy)
uint8 SUCCEEDED=2      # a distance or angle command reached its goal
uint8 ABORTED=3        # ended before its goal (stalled against an obstacle, or stopped)
uint8 REFUSED=4        # the last command was refused (blocking command running, or invalid); see message
uint8 state
string message         # why the last command was refused, clamped or aborted ("" = nothing to say)
