#include "firmware/config/validate.hpp"

#include <fmt/format.h>

#include "firmware/capture/fakenect_dump.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/geometry/mesh_check.hpp"
#include "firmware/geometry/mesh_clean.hpp"
#include "firmware/geometry/mesh_io.hpp"

namespace mimic::config {

geometry::TriMesh read_rest_mesh(const std::filesystem::path& mesh_file) {
  geometry::TriMesh mesh = geometry::read_off(mesh_file);
  geometry::clean_mesh(mesh);
  return mesh;
}

CharacterCheck check_character(const Character& character, Diagnostics& diag) {
  CharacterCheck out;
  std::error_code ec;
  if (character.mesh.empty()) return out;  // the reader already said so
  if (!std::filesystem::is_regular_file(character.mesh, ec)) {
    diag.error(character.mesh_where,
               fmt::format("mesh file {} {} (expected an OFF file; ${{MIMIC_SAMPLES}} "
                           "is the sample data: run the build's sample fetch or set "
                           "MIMIC_SAMPLES)",
                           character.mesh.string(), what_is(character.mesh)));
  } else {
    try {
      out.mesh = read_rest_mesh(character.mesh);
    } catch (const Error& e) {
      diag.error(character.mesh_where, fmt::format("mesh file unreadable: {}", e.what()));
    }
    if (out.mesh && out.mesh->vertex_count() > 0) {
      try {
        geometry::check_mesh(*out.mesh, character.mesh.string());
      } catch (const Error& e) {
        diag.error(character.mesh_where, fmt::format("the bake refuses this mesh: {} (expected "
                                                     "a manifold mesh in one piece)",
                                                     e.what()));
      }
    }
  }
  for (std::size_t i = 0; i < character.presets.size(); ++i)
    if (!std::filesystem::is_regular_file(character.presets[i], ec))
      diag.error(i < character.preset_wheres.size() ? character.preset_wheres[i] : character.where,
                 fmt::format("preset file {} {} (expected a TOML file)",
                             character.presets[i].string(), what_is(character.presets[i])));
  if (out.mesh) {
    if (out.mesh->vertex_count() == 0) {
      diag.error(character.mesh_where, "the mesh has no vertex (expected a triangle mesh)");
    } else {
      out.regions = resolve_handle_regions(character, *out.mesh, diag);
    }
  }
  return out;
}

void check_preset(const Preset& preset, const Character& /*character*/, Diagnostics& diag) {
  for (const auto& m : preset.mappings) {
    if (preset.reference)
      for (Joint j : m.joints)
        if (j == *preset.reference)
          diag.error(m.where,
                     fmt::format("handle '{}' follows {}, the preset's reference joint: "
                                 "its movement relative to itself is always zero "
                                 "(expected another joint, or reference = \"none\")",
                                 m.handle, kJointNames[static_cast<std::size_t>(index(j))]));
    if (!m.axes.x && !m.axes.y && !m.axes.z)
      diag.error(m.where, fmt::format("handle '{}' has every axis masked (axes = \"-\"): it "
                                      "never moves (expected at least one of x, y, z)",
                                      m.handle));
    if (m.scale.isZero())
      diag.error(m.where, fmt::format("handle '{}' has scale 0: it never moves (expected a "
                                      "non-zero scale)",
                                      m.handle));
  }
}

void check_kinect(const Kinect& kinect, Diagnostics& diag) {
  if (kinect.source != "replay" || kinect.replay.empty()) return;
  std::error_code ec;
  if (!std::filesystem::is_directory(kinect.replay, ec))
    diag.error(kinect.replay_where,
               fmt::format("replay folder {} {} (expected a fakenect dump folder, as "
                           "`mimic record` writes)",
                           kinect.replay.string(), what_is(kinect.replay)));
  else if (!std::filesystem::is_regular_file(kinect.replay / "INDEX.txt", ec))
    diag.error(kinect.replay_where,
               fmt::format("replay folder {} has no INDEX.txt (expected a fakenect dump folder, "
                           "as `mimic record` writes)",
                           kinect.replay.string()));
  else
    // Every file the index lists, read as the replay will: missing, truncated or corrupt frames
    // are named here rather than found by the kiosk.
    try {
      capture::validate_dump(kinect.replay);
    } catch (const Error& e) {
      diag.error(kinect.replay_where,
                 fmt::format("replay folder {} is not a usable fakenect dump: {}",
                             kinect.replay.string(), e.what()));
    }
}

void check_appliance(const Appliance& appliance, Diagnostics& diag) {
  check_kinect(appliance.kinect, diag);
  for (const auto& ac : appliance.characters) {
    check_character(ac.character, diag);
    for (const auto& p : ac.presets) check_preset(p, ac.character, diag);
  }
}

}  // namespace mimic::config
