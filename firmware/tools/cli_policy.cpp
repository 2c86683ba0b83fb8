#include "firmware/tools/cli_policy.hpp"

#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/core/file_policy.hpp"

namespace mimic::tools {
namespace {

namespace fs = std::filesystem;

constexpr const char* kOutputFile = "OUTPUT_FILE";
constexpr const char* kOutputDir = "OUTPUT_DIR";
constexpr const char* kOutputEither = "OUTPUT_PATH";

// A validator that only tags the option (found again by name in apply_output_policy).
CLI::Validator tag(const char* name) {
  CLI::Validator v([](std::string&) { return std::string(); }, "", name);
  return v;
}

// "nan", "inf", "1e999" parse as numbers but poison every computation downstream.
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& text) {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        if (end == begin) return std::string();  // not a number: CLI11's own conversion says so
        if (!std::isfinite(v)) return "'" + text + "' is not a finite number (expected one)";
        return std::string();
      },
      "", "FINITE");
}

bool has_validator(CLI::Option* opt, const char* name) {
  try {
    return opt->get_validator(name) != nullptr;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

void all_apps(CLI::App* app, std::vector<CLI::App*>& out, bool parsed_only) {
  out.push_back(app);
  const auto subs = parsed_only ? app->get_subcommands()
                                : app->get_subcommands([](const CLI::App*) { return true; });
  for (CLI::App* sub : subs) all_apps(sub, out, parsed_only);
}

void apply_output_policy(CLI::App& app) {
  std::vector<CLI::App*> apps;
  all_apps(&app, apps, true);
  // Inputs: every other value on the command line that names an existing file or folder.
  std::vector<fs::path> inputs;
  struct Output {
    fs::path path;
    bool dir;
  };
  std::vector<Output> outputs;
  for (CLI::App* a : apps)
    for (CLI::Option* opt : a->get_options()) {
      if (opt->count() == 0) continue;
      const bool file = has_validator(opt, kOutputFile), dir = has_validator(opt, kOutputDir),
                 either = has_validator(opt, kOutputEither);
      for (const std::string& value : opt->results()) {
        if (file || dir || either) {
          const bool is_dir = dir || (either && !value.empty() && value.back() == '/');
          outputs.push_back({value, is_dir});
        } else {
          struct stat st {};
          if (!value.empty() && ::stat(value.c_str(), &st) == 0) inputs.emplace_back(value);
        }
      }
    }
  for (const Output& o : outputs) {
    if (o.dir)
      check_output_dir(o.path, inputs);
    else
      check_output_file(o.path, inputs);
  }
}

}  // namespace

CLI::Option* output_file(CLI::Option* opt) {
  return opt->check(tag(kOutputFile));
}
CLI::Option* output_dir(CLI::Option* opt) {
  return opt->check(tag(kOutputDir));
}
CLI::Option* output_file_or_dir(CLI::Option* opt) {
  return opt->check(tag(kOutputEither));
}

void apply_cli_policies(CLI::App& app) {
  std::vector<CLI::App*> apps;
  all_apps(&app, apps, false);
  for (CLI::App* a : apps)
    for (CLI::Option* opt : a->get_options())
      if (opt->get_type_name().find("FLOAT") != std::string::npos) opt->check(finite_number());
}

void check_outputs(CLI::App& app) {
  apply_output_policy(app);
}

}  // namespace mimic::tools
