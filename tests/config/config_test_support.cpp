#include "tests/config/config_test_support.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/geometry/test_meshes.hpp"

namespace mimic::test {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "." + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  const fs::path dir = fs::path(MIMIC_BINARY_DIR) / "tests" / "config" / "scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

geometry::TriMesh ellipsoid(int levels, double sx, double sy, double sz) {
  geometry::TriMesh m = icosphere(levels);
  m.V.col(0) *= sx;
  m.V.col(1) *= sy;
  m.V.col(2) *= sz;
  return m;
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

RunResult run_mimic(const std::string& args, const std::string& env) {
  const fs::path tool = fs::path(MIMIC_BINARY_DIR) / "firmware" / "tools" / "mimic";
  const std::string command = env + (env.empty() ? "" : " ") + quoted(tool) + " " + args + " 2>&1";
  RunResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

}  // namespace mimic::test
