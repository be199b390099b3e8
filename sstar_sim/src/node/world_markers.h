// The world as rviz markers (visualization_msgs/MarkerArray), for the sim
// node's latched `world_markers` topic.
#ifndef SSTAR_SIM_NODE_WORLD_MARKERS_H
#define SSTAR_SIM_NODE_WORLD_MARKERS_H

#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "sstar_sim/world.h"

namespace sstar::sim {

/// One marker per object (namespace = its kind, id = its index; the text of
/// named objects as TEXT_VIEW_FACING markers in namespace "names") and one
/// for the ground, in `frame`. Rocks are drawn as the triangles of their
/// convex hull, the same solid the collision world uses.
visualization_msgs::MarkerArray worldMarkers(const World& world, const std::string& frame);

}  // namespace sstar::sim

#endif  // SSTAR_SIM_NODE_WORLD_MARKERS_H
