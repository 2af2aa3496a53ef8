// Failure modes: failures clustered in the normalised space by single linkage
// (Gower, Ross, "Minimum spanning trees and single linkage cluster analysis",
// Applied Statistics 1969: single linkage cut at a height is the connected
// components of the graph of the pairs closer than it). Two failures are linked
// when their choices are the same and their u lie within link of each other in
// root-mean-square coordinate difference, |u_a - u_b| / sqrt(n) in [0,1] units, so
// link means the same in any dimension (in 7-D, 0.15 is a Euclidean 0.40).
#pragma once

#include <vector>

#include "sim/rare/space.h"

namespace saa::sim::rare {

// The mode of each draw, numbered 0, 1, ... in the order of each mode's first draw.
std::vector<int> Modes(const std::vector<Draw>& failures, double link);

}  // namespace saa::sim::rare
