# The rover's bumpers (contact sensors): which are pressed.
#
# Published by the rover or its simulator (sstar_sim) at a fixed rate and at
# once when a bumper changes; read by the collision representation of the
# executive (sstar_mission). One entry per bumper, in the rover description's
# order (links named bumper_* in the URDF).

Header header          # stamp: time of the measurement; frame_id: base frame
string[] name          # bumper names (the URDF link names, e.g. bumper_front)
bool[] pressed         # pressed[i]: bumper name[i] touches something
bool any               # true when any bumper is pressed
