// The bundled a30 rewritten as other makers publish their robots, for the loader's tests: the
// same mechanism, so every result must equal the a30's.
#pragma once

#include <string>

namespace pronk::test {

struct A30Variant {
  // The foot link's frame kFootFrameRaise above its sphere's centre, as in URDFs whose foot
  // frame sits at the sole or higher (the link's mass and sphere stay where they were).
  bool raised_foot_frames = false;
  // The feet's collision a mesh: the config gives the contact sphere (`contact:`).
  bool mesh_feet = false;
  // Legs named FL, FR, HL, HR and listed in another order than their roles'.
  bool maker_leg_names = false;
  // Hind knees bending forward (knees in, as on ANYmal): their limits and stance mirrored.
  bool knees_in = false;
  // The base's box collision as an STL mesh of the same solid: half its size, off-centre in the
  // file, scaled 2 and turned 90° about z by the URDF (kMeshBaseMissing: a file that is not there).
  enum class MeshBase { kNo, kYes, kMissing } mesh_base = MeshBase::kNo;
};
inline constexpr double kFootFrameRaise = 0.025;

// Writes the variant's URDF and config into a folder of their own; returns the config's path.
// `gains`, when not empty, is a flow map in place of the config's `gains:` (the a30's own swing
// height): a second `gains:` is an error of its own.
std::string writeA30Variant(const A30Variant& v, const std::string& tag, const std::string& gains = "");

}  // namespace pronk::test
