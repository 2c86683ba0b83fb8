#pragma once
// A shipped character (configs/characters/NAME.toml) for the tests that run the scene set-up
// (firmware/scene) on it: its config and presets loaded, with ${MIMIC_CACHE} a test folder, and
// its cache baked there from the build tree's samples (what `mimic bake` makes).
#include <string>
#include <vector>

#include "firmware/config/config.hpp"

namespace mimic::test {

struct ShippedCharacter {
  config::Character character;
  std::vector<config::Preset> presets;  // in the order asked for
};

// Empty when the sample mesh NAME.off is in the build tree, else why a test skips.
std::string shipped_samples_missing(const std::string& name);

// folder: below <build>/tests, where the cache is baked (each test its own, as ctest runs them
// in parallel). presets: names or files of the character's presets.
ShippedCharacter bake_shipped(const std::string& name, const std::vector<std::string>& presets,
                              const std::string& folder);

}  // namespace mimic::test
