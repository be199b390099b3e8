# Thesis 5.5.2, figure 11: figure 10 (target_tracking_fig10.network.yaml) with
# collisions: Collide, triggered by the collision sensor, inhibits every
# GoToTarget instance while it backs off and turns, and ends; GoToTarget then
# resumes, while TrackTarget keeps the target in view throughout. Collide is
# the executive's supporting behaviour (5.3: the robot has bumpers), so the
# executive's own instance, executive/Collide, is the figure's Collide (the
# executive says so in a warning and adds no second one). As in figure 10,
# the network is written by hand (no mission, no compiler). Every instance is armed when the network
# starts and starts on the first relevant change of what it watches; once it
# ends it is armed again, so the behaviours chain through the
# representations they write:
#
#   TargetList changes, no current target -> SelectCurrentTarget: the head
#     of the list becomes the CurrentTarget
#   a frame, the current target not acquired -> ScanForTarget: turns the
#     mast until it is centred, marks it acquired
#   the current target acquired -> TrackTarget (the mast keeps it centred)
#     and GoToTarget (drives to it, marks it analysed within 1 m)
#   the current target analysed -> UpdateTargetList: ticks it off, clears
#     the current target, writes the list -> SelectCurrentTarget again
#
# The network has done its work when every target of the list is analysed.
# Run it with `roslaunch sstar_launch mission.launch network:=<this file>`
# (world crate_field: a crate on the way to the red target) or publish it on
# /<rover>/network; the format is in docs/network_file.md.
version: 1
name: target_tracking_fig11
description: Thesis figure 11, behaviour-based target tracking and analysis with collisions.
instances:
  - behaviour: SelectCurrentTarget
  - behaviour: ScanForTarget
  - behaviour: TrackTarget
  - behaviour: GoToTarget
    arguments: {distance: 1.0}
  - behaviour: UpdateTargetList
  - behaviour: Collide
# Written afresh when the network starts (the current target first): the
# list's change is what starts SelectCurrentTarget.
initialise: [CurrentTarget, TargetList]
until: TargetList.analysed == TargetList.count
