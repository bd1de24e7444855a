// The numbers of a URDF, read strictly before urdfdom reads them: urdfdom takes "heavy" or "3.9kg"
// for a mass of 0 (or of 3.9), a missing <mass> for 0 kg, and 1e308 or "inf" as they come. Every
// numeric attribute the loader uses (masses, inertias, origins, axes, joint limits, collision
// sizes) must be a finite number, the right count of them, within physical bounds; a fault names
// the link or joint, the attribute and the value, and every fault of the file is listed.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pronk::model {

// The faults found, one line each (empty: the numbers are sound, or the text is no URDF at all,
// which urdfdom then reports). xml: the URDF's text.
std::vector<std::string> urdfNumberFaults(const std::string& xml);

}  // namespace pronk::model
