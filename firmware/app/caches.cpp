#include "firmware/app/caches.hpp"

#include <fmt/format.h>

#include "firmware/core/error.hpp"
#include "firmware/deform/cache.hpp"

namespace mimic::app {
namespace fs = std::filesystem;

fs::path state_cache_path(const config::Character& character, const fs::path& state_dir) {
  return state_dir / "caches" / (character.name + ".cache");
}

namespace {
// Empty when `path` opens and is fresh against the character's mesh, else why not.
std::string refusal(const config::Character& character, const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return path.string() + ": no such file";
  try {
    deform::CacheOpenOptions options;
    options.source_mesh = character.mesh;
    deform::CharacterCache::open(path, options);
    return {};
  } catch (const Error& e) {
    return e.what();
  }
}
}  // namespace

CacheChoice choose_cache(const config::Character& character, const fs::path& state_dir,
                         const Baker& baker, const CacheProgress& progress) {
  CacheChoice choice;
  choice.refused = refusal(character, character.cache);
  if (choice.refused.empty()) {
    choice.path = character.cache;
    return choice;
  }
  const fs::path own = state_cache_path(character, state_dir);
  if (own != character.cache) {
    const std::string why = refusal(character, own);
    if (why.empty()) {
      choice.source = CacheChoice::Source::state;
      choice.path = own;
      return choice;
    }
    if (fs::exists(own)) choice.refused += "; " + why;
  }
  if (!baker) throw error_at(character.name, fmt::format("no usable cache ({})", choice.refused));
  try {
    fs::create_directories(own.parent_path());
    baker(character.mesh, own, [&](const std::string& phase) {
      if (progress) progress(character.name + ": " + phase);
    });
  } catch (const Error& e) {
    throw error_at(character.name, fmt::format("no usable cache ({}), and baking {} failed: {}",
                                               choice.refused, own.string(), e.what()));
  } catch (const fs::filesystem_error& e) {
    throw error_at(character.name, fmt::format("no usable cache ({}), and baking {} failed: {}",
                                               choice.refused, own.string(), e.what()));
  }
  choice.source = CacheChoice::Source::baked;
  choice.path = own;
  return choice;
}

}  // namespace mimic::app
