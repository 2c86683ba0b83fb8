#include "tests/scene/shipped_character.hpp"

#include <filesystem>

#include "firmware/config/validate.hpp"
#include "firmware/deform/bake.hpp"
#include "firmware/deform/cache.hpp"

namespace mimic::test {

namespace fs = std::filesystem;

std::string shipped_samples_missing(const std::string& name) {
  const fs::path samples(MIMIC_SAMPLES_DIR);
  if (fs::exists(samples / "meshes" / (name + ".off"))) return {};
  return "no sample mesh " + name + ".off in " + samples.string() +
         "/meshes (build the `samples` target)";
}

ShippedCharacter bake_shipped(const std::string& name, const std::vector<std::string>& presets,
                              const std::string& folder) {
  const fs::path dir = fs::path(MIMIC_BINARY_DIR) / "tests" / folder;
  fs::create_directories(dir);
  config::LoadOptions options;
  options.variables["MIMIC_SAMPLES"] = MIMIC_SAMPLES_DIR;
  options.variables["MIMIC_CACHE"] = dir.string();
  ShippedCharacter shipped;
  shipped.character = config::load_character(
      fs::path(MIMIC_SOURCE_DIR) / "configs" / "characters" / (name + ".toml"), options);
  for (const std::string& preset : presets)
    shipped.presets.push_back(config::load_preset_named(shipped.character, preset, options));
  const config::Character& c = shipped.character;
  deform::bake(config::read_rest_mesh(c.mesh), {},
               deform::source_hash(c.mesh, deform::bake_params({})), c.cache);
  return shipped;
}

}  // namespace mimic::test
