#pragma once

#include <vector>

#include "followahead/local_field.hpp"
#include "followahead/pose.hpp"
#include "followahead/world.hpp"

namespace followahead {

/// One way the person may go: poses at the prediction's times and how likely it is.
struct Hypothesis {
  std::vector<TimedPose> poses;
  double weight = 1.0;
};

/// The ways a walking person may go on a map, from a constant-velocity prediction: people walk along free
/// space, round corners and through doors, not through shelves. From the person's position, shortest paths
/// that keep `clearance` from obstacles (and prefer the middle of a corridor) reach every place the person
/// could be at the prediction's end, walking at its speed; the places whose bearing lies within 100 deg of
/// the person's heading are grouped by bearing (10 deg sectors, neighbours merged), and each group is one
/// hypothesis: the person walks the path to its place best aligned with their heading. (Looking 1.5 m
/// further, so that a corner still being rounded at the end does not draw the way into its far side, scored
/// worse on the development suite: 0.046 against 0.164 reward a step on the synthetic rooms.) Weights fall
/// off with the angle between the heading and that place's bearing, exp(-(angle / 45 deg)^2), normalised over
/// the (at most) three heaviest; a corridor gives one way, a fork two or three, equally likely when equally
/// far off the heading.
///
/// A standing person, a world without obstacles, or no way within the cone gives `base` alone. base[0] is
/// kept in every hypothesis, and every hypothesis has base's times. `field` is scratch space (its buffers are
/// reused).
void predictAlongFreeSpace(const World& world, double clearance, const std::vector<TimedPose>& base,
                           LocalField& field, std::vector<Hypothesis>& hypotheses);

}  // namespace followahead
