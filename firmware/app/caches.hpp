#pragma once
// A character's cache at mimicd's start. The package ships caches baked on the build host; when
// one is missing, stale (its mesh changed) or refused (corrupt, another version), the board bakes
// its own into the state folder (/var/lib/mimic/caches, systemd's StateDirectory) and uses that,
// now and at later starts; when that cannot be done either, the character is skipped. The bake
// runs in a process of its own (bake_process.hpp: mimic-bake), so mimicd links no bake code.
#include <filesystem>
#include <functional>
#include <string>

#include "firmware/app/bake_process.hpp"
#include "firmware/config/config.hpp"

namespace mimic::app {

struct CacheChoice {
  enum class Source { configured, state, baked };
  Source source = Source::configured;
  std::filesystem::path path;
  std::string refused;  // why the configured cache (and the state folder's) could not be used
};

// Called as each bake phase starts ("armadillo: eigenfields"), for the STATUS line. An exception
// it throws (other than mimic::Error) ends the bake and leaves choose_cache as it is: nothing
// half-written stays behind.
using CacheProgress = std::function<void(const std::string& what)>;

// The state folder's cache for `character`: state_dir/caches/<name>.cache.
std::filesystem::path state_cache_path(const config::Character& character,
                                       const std::filesystem::path& state_dir);

// The configured cache when it opens and is fresh against the character's mesh; else the state
// folder's when that one is; else (a `baker` given) a new bake into the state folder. Throws
// mimic::Error naming every file refused and why when none is usable.
CacheChoice choose_cache(const config::Character& character, const std::filesystem::path& state_dir,
                         const Baker& baker, const CacheProgress& progress = {});

}  // namespace mimic::app
