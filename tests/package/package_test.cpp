// The .deb as an installer gets it (target `deb`: cpack on this build tree): what dpkg-deb shows
// of its files and control data, then an install into a scratch root with dpkg --root (the
// maintainer scripts run chrootless and honour DPKG_ROOT, as Debian's chrootless installs do),
// the unit checked there by systemd-analyze, a reinstall over an edited conffile, a remove and a
// purge. Needs dpkg, deb-systemd-helper and systemd-analyze (toolchains/install-deps).
#include <sys/stat.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mimic::test {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct Shell {
  int status = -1;
  std::string output;  // stdout and stderr
};

Shell run(const std::string& command) {
  Shell r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kDeb(MIMIC_DEB);

// The files the kiosk needs, where the board looks for them.
const char* const kFiles[] = {
    "./usr/bin/mimicd",
    "./usr/libexec/mimic/mimic-bake",
    "./usr/lib/systemd/system/mimicd.service",
    "./usr/lib/sysusers.d/mimic.conf",
    "./usr/lib/tmpfiles.d/mimic.conf",
    "./usr/lib/modules-load.d/mimic.conf",
    "./usr/lib/udev/rules.d/70-mimic.rules",
    "./etc/mimic/mimic.toml",
    "./etc/mimic/characters/armadillo.toml",
    "./etc/mimic/characters/man.toml",
    "./etc/mimic/characters/cow.toml",
    "./etc/mimic/characters/diplodocus.toml",
    "./etc/mimic/presets/armadillo-mirror.toml",
    "./etc/mimic/presets/diplodocus-neck.toml",
    "./usr/share/mimic/samples/meshes/armadillo.off",
    "./usr/share/mimic/samples/meshes/diplodocus.off",
    "./usr/share/mimic/samples/caches/armadillo.cache",
    "./usr/share/mimic/samples/caches/man.cache",
    "./usr/share/mimic/samples/caches/cow.cache",
    "./usr/share/mimic/samples/caches/diplodocus.cache",
    "./usr/share/doc/mimic/README.md",
};

TEST(Package, FilesAndControlData) {
  ASSERT_TRUE(fs::exists(kDeb)) << kDeb << " (build the `deb` target)";
  const Shell contents = run("dpkg-deb --contents " + quoted(kDeb));
  ASSERT_EQ(contents.status, 0) << contents.output;
  for (const char* file : kFiles) {
    SCOPED_TRACE(file);
    // "-rw-r--r-- root/root  1234 2024-01-01 00:00 ./etc/mimic/mimic.toml"
    const std::regex line(std::string("(^|\n)([-a-z]{10}) root/root +[0-9]+ [^\n]* ") + file +
                          "(\n|$)");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(contents.output, m, line)) << contents.output;
    const bool program = std::string(file) == "./usr/bin/mimicd" ||
                         std::string(file) == "./usr/libexec/mimic/mimic-bake";
    EXPECT_EQ(m[2].str(), program ? "-rwxr-xr-x" : "-rw-r--r--");
  }
  const Shell fields = run("dpkg-deb --field " + quoted(kDeb) + " Package Architecture Depends");
  ASSERT_EQ(fields.status, 0) << fields.output;
  EXPECT_THAT(fields.output, HasSubstr("Package: mimic\n"));
  EXPECT_THAT(fields.output, HasSubstr("Architecture: " MIMIC_DEB_ARCH "\n"));
  for (const char* dep : {"libgpiod2", "libfreenect0.5", "libsystemd0", "libegl1", "libgbm1",
                          "systemd", "init-system-helpers", "libgl1-mesa-dri"})
    EXPECT_THAT(fields.output, HasSubstr(dep)) << dep;

  // Every file under /etc a conffile; the scripts executable.
  const fs::path control = fs::path(MIMIC_BINARY_DIR) / "tests" / "package" / "control";
  fs::remove_all(control);
  ASSERT_EQ(run("dpkg-deb --control " + quoted(kDeb) + " " + quoted(control)).status, 0);
  const std::string conffiles = read(control / "conffiles");
  for (const char* file : kFiles) {
    if (std::string(file).starts_with("./etc/")) {
      EXPECT_THAT(conffiles, HasSubstr(std::string(file).substr(1) + "\n")) << file;
    }
  }
  for (const char* script : {"postinst", "prerm", "postrm"}) {
    struct stat st {};
    ASSERT_EQ(::stat((control / script).c_str(), &st), 0) << script;
    EXPECT_EQ(st.st_mode & 0777, 0755u) << script;
    EXPECT_EQ(run("sh -n " + quoted(control / script)).status, 0) << script;
  }
}

class ScratchRoot : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(fs::exists(kDeb)) << kDeb << " (build the `deb` target)";
    root_ = fs::path(MIMIC_BINARY_DIR) / "tests" / "package" /
            ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(root_);
    for (const char* dir : {"var/lib/dpkg/info", "var/lib/dpkg/updates", "var/lib/dpkg/triggers",
                            "etc", "usr/lib/systemd", "usr/bin", "usr/sbin"})
      fs::create_directories(root_ / dir);
    // Merged /usr, as every Debian 12 system is.
    for (const char* dir : {"lib", "bin", "sbin"})
      fs::create_directory_symlink(fs::path("usr") / dir, root_ / dir);
    std::ofstream(root_ / "var/lib/dpkg/status").flush();
    std::ofstream(root_ / "var/lib/dpkg/available").flush();
    // What the package's Depends bring for systemd-analyze to check the unit against: systemd's
    // own units (sysinit.target, ...) and kill(1) for ExecReload, taken from this machine.
    fs::copy("/lib/systemd/system", root_ / "usr/lib/systemd/system",
             fs::copy_options::recursive | fs::copy_options::copy_symlinks);
    fs::copy_file("/usr/bin/kill", root_ / "usr/bin/kill");
  }
  // dpkg on the scratch root: the package's dependencies are not installed there, and its
  // scripts run on this machine with DPKG_ROOT set. The cross presets install their own
  // architecture's package (arm64, armhf) into it: the scratch root is not this machine.
  Shell dpkg(const std::string& args) {
    return run("dpkg --root=" + quoted(root_) +
               " --force-script-chrootless --force-depends --force-not-root --force-architecture "
               "--log=/dev/null " +
               args);
  }
  fs::path root_;
};

TEST_F(ScratchRoot, InstallRemovePurge) {
  const Shell install = dpkg("--install " + quoted(kDeb));
  ASSERT_EQ(install.status, 0) << install.output;
  for (const char* file : kFiles) EXPECT_TRUE(fs::exists(root_ / file)) << file;

  // postinst: the service user and its groups (sysusers), the state folder (tmpfiles), the unit
  // enabled (deb-systemd-helper); nothing started (DPKG_ROOT).
  const std::string passwd = read(root_ / "etc/passwd");
  const std::string group = read(root_ / "etc/group");
  EXPECT_THAT(passwd, HasSubstr("mimic:x:"));
  EXPECT_THAT(passwd, HasSubstr(":/var/lib/mimic:"));
  for (const char* g : {"gpio", "plugdev", "video", "render"})
    EXPECT_TRUE(std::regex_search(group, std::regex(std::string("(^|\n)") + g + ":x:[0-9]+:mimic")))
        << g << " in\n"
        << group;
  EXPECT_TRUE(fs::is_directory(root_ / "var/lib/mimic/caches"));
  const fs::path wants = root_ / "etc/systemd/system/multi-user.target.wants/mimicd.service";
  ASSERT_TRUE(fs::is_symlink(wants));
  EXPECT_EQ(fs::read_symlink(wants), "/lib/systemd/system/mimicd.service");

  // The unit as installed: it verifies, and its exposure stays within issue 13's bound.
  const Shell verify = run("systemd-analyze verify --root=" + quoted(root_) + " mimicd.service");
  EXPECT_EQ(verify.status, 0) << verify.output;
  EXPECT_EQ(verify.output, "");
  const Shell security =
      run("systemd-analyze security --offline=yes --threshold=20 --root=" + quoted(root_) +
          " mimicd.service");
  EXPECT_EQ(security.status, 0) << security.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(security.output, m,
                                std::regex("Overall exposure level for mimicd.service: ([0-9.]+)")))
      << security.output;
  EXPECT_LE(std::stod(m[1].str()), 2.0) << security.output;

  // An administrator's edit of the config survives a reinstall.
  std::ofstream(root_ / "etc/mimic/mimic.toml", std::ios::app) << "# edited on the board\n";
  const Shell again = dpkg("--force-confold --install " + quoted(kDeb));
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_THAT(read(root_ / "etc/mimic/mimic.toml"), HasSubstr("# edited on the board"));

  // Remove: the files go, the conffiles and the state stay, the unit is masked.
  const Shell remove = dpkg("--remove mimic");
  ASSERT_EQ(remove.status, 0) << remove.output;
  EXPECT_FALSE(fs::exists(root_ / "usr/bin/mimicd"));
  EXPECT_FALSE(fs::exists(root_ / "usr/share/mimic/samples/caches/armadillo.cache"));
  EXPECT_TRUE(fs::exists(root_ / "etc/mimic/mimic.toml"));
  EXPECT_FALSE(fs::exists(wants));
  EXPECT_TRUE(fs::is_symlink(root_ / "etc/systemd/system/mimicd.service"));  // masked
  EXPECT_EQ(fs::read_symlink(root_ / "etc/systemd/system/mimicd.service"), "/dev/null");

  // Purge: the conffiles, the state folder and the mask go too.
  const Shell purge = dpkg("--purge mimic");
  ASSERT_EQ(purge.status, 0) << purge.output;
  EXPECT_FALSE(fs::exists(root_ / "etc/mimic/mimic.toml"));
  EXPECT_FALSE(fs::exists(root_ / "var/lib/mimic"));
  EXPECT_FALSE(fs::is_symlink(root_ / "etc/systemd/system/mimicd.service"));
  EXPECT_THAT(read(root_ / "etc/passwd"), HasSubstr("mimic:x:"));  // system users stay
}

}  // namespace
}  // namespace mimic::test
