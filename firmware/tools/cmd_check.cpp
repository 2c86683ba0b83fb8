// `mimic check CONFIG`: validates an appliance config (and every character and preset it names),
// one character file (and its presets), or one preset file (against the character(s) listing it:
// --character, else the character files beside it and in ../characters): types, ranges, joint and
// handle names, files present, handle regions non-empty and disjoint, caches present and fresh.
// Every problem is printed as file:line:column: what was expected; the exit status is 0 only
// when there is none.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "firmware/config/config.hpp"
#include "firmware/config/validate.hpp"
#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/deform/cache.hpp"

namespace mimic::tools {

namespace {

// The cache: present, valid, baked from this very mesh file, with as many vertices.
void check_cache(const config::Character& c, const config::CharacterCheck& checked,
                 config::Diagnostics& diag) {
  std::error_code ec;
  const std::string bake = fmt::format("mimic bake {} -o {}", c.mesh.string(), c.cache.string());
  if (!std::filesystem::is_regular_file(c.cache, ec)) {
    diag.error(c.cache_where, fmt::format("cache {} {} (expected a baked cache: run `{}`)",
                                          c.cache.string(), what_is(c.cache), bake));
    return;
  }
  if (!checked.mesh) return;  // the mesh problem is reported already; freshness needs the mesh
  try {
    deform::CacheOpenOptions options;
    options.source_mesh = c.mesh;
    const auto cache = deform::CharacterCache::open(c.cache, options);
    if (cache.vertex_count() != checked.mesh->vertex_count())
      diag.error(c.cache_where,
                 fmt::format("cache has {} vertices but the mesh {} (expected a "
                             "cache of this mesh: run `{}`)",
                             cache.vertex_count(), checked.mesh->vertex_count(), bake));
  } catch (const Error& e) {
    diag.error(c.cache_where, fmt::format("cache unusable: {} (run `{}`)", e.what(), bake));
  }
}

void check_character_fully(const config::Character& c, const std::vector<config::Preset>& presets,
                           config::Diagnostics& diag) {
  const auto checked = config::check_character(c, diag);
  check_cache(c, checked, diag);
  for (const auto& p : presets) config::check_preset(p, c, diag);
}

struct CheckArgs {
  std::string config;
  std::string character;  // for a preset file: the character to check it against
  bool quiet = false;
};

namespace fs = std::filesystem;

fs::path normal(const fs::path& p) {
  return fs::absolute(p).lexically_normal();
}

// The character files that list `preset` among their presets: in the preset's folder and in
// ../characters (the layout of configs/).
std::vector<fs::path> characters_listing(const fs::path& preset,
                                         const config::LoadOptions& options) {
  std::vector<fs::path> out;
  const fs::path target = normal(preset);
  for (const fs::path& dir :
       {target.parent_path(), target.parent_path().parent_path() / "characters"}) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      if (config::config_kind(f) != config::ConfigKind::character) continue;
      config::Diagnostics ignored;  // only what it lists matters here
      const auto c = config::read_character(f, options, ignored);
      for (const auto& p : c.presets)
        if (normal(p) == target && std::find(out.begin(), out.end(), normal(f)) == out.end())
          out.push_back(normal(f));
    }
  }
  return out;
}

// A preset file checked with its character (which must list it, or be given explicitly).
int check_preset_file(const CheckArgs& args, const config::LoadOptions& options,
                      config::Diagnostics& diag) {
  std::vector<fs::path> owners;
  if (!args.character.empty())
    owners.push_back(args.character);
  else
    owners = characters_listing(args.config, options);
  if (owners.empty()) {
    diag.error({normal(args.config).string(), 0, 0},
               "no character file lists this preset (expected one beside it or in "
               "../characters; or name it with --character FILE)");
    return 0;
  }
  for (const auto& file : owners) {
    const auto c = config::read_character(file, options, diag);
    const auto p = config::read_preset(args.config, c, options, diag);
    check_character_fully(c, {p}, diag);
  }
  return static_cast<int>(owners.size());
}

void run_check(const CheckArgs& args) {
  // The file named on the command line first: missing, special or huge is not a config problem
  // to list but an input that is not there (exit 66; 65 when too large).
  check_input_file(args.config, input_limit::config);
  const auto options = config::default_load_options();
  config::Diagnostics diag;
  int characters = 0, presets = 0;
  switch (config::config_kind(args.config)) {
    case config::ConfigKind::character: {
      const auto c = config::read_character(args.config, options, diag);
      std::vector<config::Preset> list;
      for (const auto& file : c.presets)
        list.push_back(config::read_preset(file, c, options, diag));
      check_character_fully(c, list, diag);
      characters = 1;
      presets = static_cast<int>(list.size());
      break;
    }
    case config::ConfigKind::preset:
      characters = check_preset_file(args, options, diag);
      presets = 1;
      break;
    default: {  // an appliance, or something unreadable that read_appliance will describe
      const auto a = config::read_appliance(args.config, options, diag);
      config::check_kinect(a.kinect, diag);
      for (const auto& ac : a.characters) {
        check_character_fully(ac.character, ac.presets, diag);
        presets += static_cast<int>(ac.presets.size());
      }
      characters = static_cast<int>(a.characters.size());
      break;
    }
  }
  for (const auto& d : diag.items)
    std::fprintf(stderr, "%s: %s\n", d.where.str().c_str(), d.message.c_str());
  if (!diag.ok())
    throw Error(fmt::format("{}: {} problem{} found", args.config, diag.items.size(),
                            diag.items.size() == 1 ? "" : "s"));
  if (!args.quiet)
    std::printf("%s: OK (%d character%s, %d preset%s)\n", args.config.c_str(), characters,
                characters == 1 ? "" : "s", presets, presets == 1 ? "" : "s");
}

}  // namespace

void register_check(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate an appliance or character config (files, regions, caches); exit 0 if all is well");
  cmd->add_option("config", args->config, "Appliance config (mimic.toml) or a character file")
      ->required();
  cmd->add_option("--character", args->character,
                  "For a preset file: the character file to check it against (default: the "
                  "character files that list it)");
  cmd->add_flag("-q,--quiet", args->quiet, "Print nothing when all is well");
  cmd->callback([args] { run_check(*args); });
}

}  // namespace mimic::tools
