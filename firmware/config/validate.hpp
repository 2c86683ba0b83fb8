#pragma once
// The validation behind `mimic check`: what the reader cannot see from one file alone. Files
// present and readable, handle regions non-empty and disjoint on the actual mesh, presets that
// make sense for their character. Every problem goes to `diag` with the file:line:column of the
// value at fault and what was expected. (Cache freshness needs the deformation module and is
// checked by the tool, firmware/tools/cmd_check.cpp.)
#include <optional>
#include <vector>

#include "firmware/config/config.hpp"
#include "firmware/config/handle_regions.hpp"
#include "firmware/geometry/mesh.hpp"

namespace mimic::config {

// The character's rest mesh as the bake sees it: the OFF file with bit-identical vertices welded,
// collapsed faces and unused vertices dropped (geometry::clean_mesh, what the import does), so
// vertex indices (handle regions) agree with the cache's. Throws mimic::Error naming the file.
geometry::TriMesh read_rest_mesh(const std::filesystem::path& mesh_file);

struct CharacterCheck {
  std::optional<geometry::TriMesh> mesh;  // when it could be read
  std::vector<Region> regions;            // per handle (empty when the mesh could not be read)
};

// The mesh readable and bakeable (geometry::check_mesh), the regions resolved on it (non-empty,
// disjoint), the preset files present.
CharacterCheck check_character(const Character& character, Diagnostics& diag);

// A preset against its character: a mapped joint that is the reference joint moves by nothing
// relative to itself; a mapping with every axis masked, or scaled by 0, moves nothing. (Handles
// the reader already checked: names, anchors, duplicates.)
void check_preset(const Preset& preset, const Character& character, Diagnostics& diag);

// The Kinect settings: with source = "replay", the dump folder present with its INDEX.txt.
void check_kinect(const Kinect& kinect, Diagnostics& diag);

// The appliance: check_kinect, and check_character and check_preset for every character and
// preset it names.
void check_appliance(const Appliance& appliance, Diagnostics& diag);

}  // namespace mimic::config
