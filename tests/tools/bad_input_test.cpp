// `mimic` fed what a hostile or careless user would feed it: special files, huge or truncated
// files, headers declaring more than the file holds, hierarchies and keys nested past any real
// file, numbers that are not finite, outputs onto devices, FIFOs and the inputs themselves. One
// table; each row runs the real tool as a child and asserts its exit status (sysexits.h), that
// the message names the file and the reason, its peak resident memory (wait4's rusage), that it
// also fails cleanly under an address-space limit (RLIMIT_AS), and that nothing was written: the
// output folder stays empty and every input is as it was.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;  // ASan reserves terabytes of shadow: no RLIMIT_AS runs
#else
constexpr bool kSanitized = false;
#endif

// The tool's peak resident memory on any bad input: its own baseline (libraries, assimp, the
// heap) plus what a bounded reader may hold. Under ASan the shadow and quarantine add more.
constexpr long kMaxRssKb = kSanitized ? 1024 * 1024 : 200 * 1024;
// The address space the tool gets in the RLIMIT_AS runs: an input that made a reader reserve
// gigabytes would fail here as "out of memory" (status 70) instead of its expected status.
constexpr rlim_t kAddressSpace = rlim_t{2} << 30;

struct ChildRun {
  int status = -1;      // exit status, or -signal
  long max_rss_kb = 0;  // ru_maxrss
  std::string output;   // stdout and stderr
};

// Runs the tool with `args`, in `cwd`, optionally under RLIMIT_AS; stdin is /dev/null.
ChildRun run_tool(const std::vector<std::string>& args, bool limit_address_space) {
  const fs::path tool = fs::path(MIMIC_BINARY_DIR) / "firmware" / "tools" / "mimic";
  int pipe_fd[2];
  if (::pipe(pipe_fd) != 0) return {};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipe_fd[1], 1);
    ::dup2(pipe_fd[1], 2);
    ::close(pipe_fd[0]);
    ::close(pipe_fd[1]);
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(null_fd, 0);
    if (limit_address_space) {
      const rlimit lim{kAddressSpace, kAddressSpace};
      ::setrlimit(RLIMIT_AS, &lim);
    }
    std::vector<char*> argv;
    std::string tool_s = tool.string();
    argv.push_back(tool_s.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(tool_s.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(pipe_fd[1]);
  ChildRun r;
  char buf[4096];
  for (ssize_t n; (n = ::read(pipe_fd[0], buf, sizeof buf)) > 0;)
    r.output.append(buf, static_cast<std::size_t>(n));
  ::close(pipe_fd[0]);
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  r.max_rss_kb = usage.ru_maxrss;
  return r;
}

void write_file(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A small closed surface (an octahedron) as OFF.
const char* kGoodOff =
    "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
    "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";

std::string deep_bvh(int depth) {
  std::string s = "HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 0\n";
  for (int i = 0; i < depth; ++i) s += "JOINT j\n{\nOFFSET 0 0 1\nCHANNELS 0\n";
  for (int i = 0; i <= depth; ++i) s += "}\n";
  return s + "MOTION\nFrames: 1\nFrame Time: 0.033\n\n";
}

std::string bvh_with(const std::string& offset, const std::string& value) {
  return "HIERARCHY\nROOT Hips\n{\nOFFSET " + offset +
         "\nCHANNELS 3 Xrotation Yrotation Zrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\n"
         "MOTION\nFrames: 1\nFrame Time: 0.033\n0 " +
         value + " 0\n";
}

// A GLB whose one accessor declares a billion elements in a file of a few hundred bytes.
std::string glb_bomb() {
  std::string json =
      R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":36}],)"
      R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":1000000000,"type":"VEC3"}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
      R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
  while (json.size() % 4) json += ' ';
  std::string bin(36, '\0');
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const auto total = static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size());
  return "glTF" + u32(2) + u32(total) + u32(static_cast<std::uint32_t>(json.size())) +
         u32(0x4E4F534A) + json + u32(static_cast<std::uint32_t>(bin.size())) + u32(0x004E4942) +
         bin;
}

std::string stl_bomb() {
  std::string s(80, 'x');
  const std::uint32_t n = 0xFFFFFFFFu;
  s.append(reinterpret_cast<const char*>(&n), 4);
  return s + std::string(50, '\0');
}

const char* kDepthName = "d-1700000000.000000-1000000.pgm";

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::path(MIMIC_BINARY_DIR) / "tests" / "tools" / "scratch";
    fs::remove_all(root_);
    in_ = root_ / "in";
    fs::create_directories(in_);
    // Special files under every name a reader could be given.
    for (const char* name : {"fifo.off", "fifo.ply", "fifo.bvh", "fifo.toml"})
      ::mkfifo((in_ / name).c_str(), 0644);
    for (const char* name : {"dir.off", "dir.ply", "dir.bvh", "dir.toml"})
      fs::create_directories(in_ / name);
    // Sparse: the size is checked before a byte is read, so no disk is used.
    for (const auto& [name, size] :
         std::map<std::string, std::uintmax_t>{{"huge.off", std::uintmax_t{3} << 30},
                                               {"huge.ply", std::uintmax_t{3} << 30},
                                               {"huge.bvh", std::uintmax_t{100} << 20},
                                               {"huge.toml", std::uintmax_t{10} << 20}}) {
      write_file(in_ / name, "");
      fs::resize_file(in_ / name, size);
    }
    write_file(in_ / "good.off", kGoodOff);
    fs::create_hard_link(in_ / "good.off", in_ / "good-link.off");
    write_file(in_ / "nan.off",
               "OFF\n4 4 0\nnan 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"
               "3 1 2 3\n3 0 2 3\n");
    write_file(in_ / "far.off",
               "OFF\n4 4 0\n1e300 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n"
               "3 1 2 3\n3 0 2 3\n");
    write_file(in_ / "count.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
    write_file(in_ / "bomb.ply",
               "ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\n"
               "property float y\nproperty float z\nelement face 4000000000\n"
               "property list uchar int vertex_indices\nend_header\n0 0 0\n");
    write_file(in_ / "bomb-binary.ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
               "property float y\nproperty float z\nelement face 3000000000\n"
               "property list uchar int vertex_indices\nend_header\n" +
                   std::string(36, '\0'));
    // Found by fuzz_mesh: a face list with a stray real number leaves assimp's PLY loader with an
    // empty face, on which its triangulation asserted (abort) before the faces were checked.
    write_file(in_ / "empty-face.ply",
               "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
               "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
               "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1.0\nelem\n3 0 1 3\n"
               "3 1 2 3\n3 0 3 2\n");
    // Found by fuzz_mesh too: NUL bytes in a PLY header made assimp's loader loop for ever.
    write_file(in_ / "nul-header.ply",
               std::string("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty "
                           "float y\nproperty float z\nelement face 4\nproperty list uchar int "
                           "vertex_") +
                   std::string(7, '\0') +
                   "\x04"
                   "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 1 2 3\n"
                   "3 0 3 2\n");
    // Found by fuzz_mesh as well: a PLY header that never reaches end_header (the file ends
    // after its property lines) made assimp's loader loop for ever.
    write_file(in_ / "unended-header.ply",
               "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\n3 0 3 2\n");
    write_file(in_ / "bomb.stl", stl_bomb());
    write_file(in_ / "bomb.glb", glb_bomb());
    write_file(in_ / "deep.bvh", deep_bvh(100000));
    write_file(in_ / "far.bvh", bvh_with("1e300 0 0", "0"));
    write_file(in_ / "nan.bvh", bvh_with("0 0 0", "nan"));
    write_file(in_ / "inf.bvh", bvh_with("0 0 0", "inf"));
    std::string dotted = "a";
    for (int i = 0; i < 100000; ++i) dotted += ".a";
    write_file(in_ / "dotted.toml", dotted + " = 1\n");
    write_file(in_ / "nested.toml", "x = " + std::string(100000, '[') + "\n");
    write_file(
        in_ / "inline.toml", "x = " + [] {
          std::string s;
          for (int i = 0; i < 50000; ++i) s += "{a=";
          return s;
        }() + "\n");
    // Replay folders: an index naming a missing frame; a truncated frame.
    fs::create_directories(in_ / "dump-missing");
    write_file(in_ / "dump-missing" / "INDEX.txt", std::string(kDepthName) + "\n");
    fs::create_directories(in_ / "dump-truncated");
    write_file(in_ / "dump-truncated" / "INDEX.txt", std::string(kDepthName) + "\n");
    write_file(in_ / "dump-truncated" / kDepthName, "P5 640 480 65535\n" + std::string(100, 'x'));
    write_file(in_ / "replay-missing.toml",
               "[kinect]\nsource = \"replay\"\nreplay = \"dump-missing\"\n");
    write_file(in_ / "replay-truncated.toml",
               "[kinect]\nsource = \"replay\"\nreplay = \"dump-truncated\"\n");
    snapshot_ = snapshot();
  }

  // What every input is: type and, for regular files under 1 MB, the bytes.
  static std::map<std::string, std::string> snapshot() {
    std::map<std::string, std::string> s;
    for (const auto& e : fs::recursive_directory_iterator(in_)) {
      struct stat st {};
      ::lstat(e.path().c_str(), &st);
      std::string v = fmt::format("mode {:o} size {}", st.st_mode, st.st_size);
      if (S_ISREG(st.st_mode) && st.st_size < (1 << 20)) v += read_all(e.path());
      s[e.path().string()] = v;
    }
    return s;
  }

  static fs::path root_, in_;
  static std::map<std::string, std::string> snapshot_;
};

fs::path BadInput::root_, BadInput::in_;
std::map<std::string, std::string> BadInput::snapshot_;

struct Row {
  std::vector<std::string> args;    // "IN/" and "OUT/" are replaced by the folders
  int status;                       // sysexits.h
  std::vector<std::string> expect;  // substrings of the message ("IN/" replaced too)
};

std::vector<Row> rows() {
  // Bad input files by reader, with the status and reason each must give.
  struct Bad {
    std::string file;
    int status;
    std::string reason;
  };
  const std::vector<Bad> meshes = {
      {"IN/missing.off", 66, "no such file"},
      {"IN/dir.off", 66, "is a directory, not a regular file"},
      {"IN/fifo.off", 66, "is a FIFO, not a regular file"},
      {"IN/fifo.ply", 66, "is a FIFO, not a regular file"},
      {"/dev/zero", 66, "is a character device, not a regular file"},
      {"/dev/null", 66, "is a character device, not a regular file"},
      {"IN/huge.off", 65, "more than the"},
      {"IN/huge.ply", 65, "more than the"},
      {"IN/nan.off", 65, "not a vertex coordinate"},
      {"IN/far.off", 65, "not a vertex coordinate"},
      {"IN/count.off", 65, "the vertex count"},
      {"IN/bomb.ply", 65, "declares 4000000000 vertex"},
      {"IN/bomb-binary.ply", 65, "declares 3000000000 face"},
      {"IN/empty-face.ply", 65, "names no vertex"},
      {"IN/nul-header.ply", 65, "expected a text header"},
      {"IN/unended-header.ply", 65, "no PLY end_header"},
      {"IN/bomb.stl", 65, "declares 4294967295 triangles"},
      {"IN/bomb.glb", 65, "declares 1000000000 accessor elements"},
  };
  std::vector<Row> out;
  for (const Bad& m : meshes) {
    out.push_back({{"bake", m.file, "-o", "OUT/x.cache"}, m.status, {m.file, m.reason}});
    out.push_back({{"mesh", "check", m.file}, m.status, {m.file, m.reason}});
    out.push_back({{"mesh", "convert", m.file, "-o", "OUT/x.off"}, m.status, {m.file, m.reason}});
  }
  const std::vector<Bad> clips = {
      {"IN/missing.bvh", 66, "no such file"},
      {"IN/dir.bvh", 66, "is a directory"},
      {"IN/fifo.bvh", 66, "is a FIFO"},
      {"/dev/zero", 66, "is a character device"},
      {"IN/huge.bvh", 65, "more than the"},
      {"IN/deep.bvh", 65, "joints nested more than 64 deep"},
      {"IN/far.bvh", 65, "an offset of 1e300"},
      {"IN/nan.bvh", 65, "expected a number, found 'nan'"},
      {"IN/inf.bvh", 65, "expected a number, found 'inf'"},
  };
  for (const Bad& c : clips)
    out.push_back({{"simulate", "--bvh", c.file, "--frames", "2", "--out", "OUT/sim"},
                   c.status,
                   {c.file, c.reason}});
  const std::vector<Bad> configs = {
      {"IN/missing.toml", 66, "no such file"},
      {"IN/dir.toml", 66, "is a directory"},
      {"IN/fifo.toml", 66, "is a FIFO"},
      {"/dev/null", 66, "is a character device"},
      {"IN/huge.toml", 65, "more than the"},
      {"IN/dotted.toml", 65, "a dotted key of more than 32 parts"},
      {"IN/nested.toml", 65, "nested more than 32 deep"},
      {"IN/inline.toml", 65, "nested more than 32 deep"},
      {"IN/replay-missing.toml", 65, "which is missing"},
      {"IN/replay-truncated.toml", 65, kDepthName},
  };
  for (const Bad& c : configs) out.push_back({{"check", c.file}, c.status, {c.file, c.reason}});
  for (const Bad& d : std::vector<Bad>{{"IN/dump-missing", 65, "which is missing"},
                                       {"IN/dump-truncated", 65, kDepthName},
                                       {"IN/missing-dump", 65, "IN/missing-dump"},
                                       {"/dev/null", 65, "/dev/null"}})
    out.push_back({{"track", d.file}, d.status, {d.reason}});
  // Outputs: never a device, a FIFO, an input (by any name) or a folder that does not exist.
  for (const std::vector<std::string>& cmd :
       {std::vector<std::string>{"mesh", "convert", "IN/good.off", "-o"},
        std::vector<std::string>{"bake", "IN/good.off", "-o"},
        std::vector<std::string>{"mesh", "subdivide", "IN/good.off", "-o"}}) {
    for (const auto& [target, reason] : std::vector<std::pair<std::string, std::string>>{
             {"/dev/null", "is a character device; an output goes only to a regular file"},
             {"IN/fifo.off", "is a FIFO; an output goes only"},
             {"IN/dir.off", "is a directory; an output goes only"},
             {"IN/good.off", "is the input IN/good.off"},
             {"IN/good-link.off", "is the input IN/good.off"},
             {"IN/../in/good.off", "is the input IN/good.off"},
             {"OUT/no/such/folder/x.off", "does not exist"}}) {
      std::vector<std::string> args = cmd;
      args.push_back(target);
      out.push_back({args, 73, {target + ": ", reason}});
    }
  }
  out.push_back({{"simulate", "--out", "/dev/null", "--frames", "2"}, 73, {"/dev/null: is a"}});
  out.push_back({{"simulate", "--out", "IN/good.off", "--frames", "2"}, 73, {"IN/good.off: is a"}});
  // Numbers: every floating-point option refuses what is not finite; counts have bounds.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"simulate", "--out", "OUT/sim", "--yaw", "nan"},
        std::vector<std::string>{"simulate", "--out", "OUT/sim", "--height", "inf"},
        std::vector<std::string>{"simulate", "--out", "OUT/sim", "--speed", "-inf"},
        std::vector<std::string>{"simulate", "--out", "OUT/sim", "--distance", "1e999"},
        std::vector<std::string>{"bench", "deform", "IN/x.cache", "--handle-weight", "nan"},
        std::vector<std::string>{"frames", "IN", "--min-coverage", "nan"},
        std::vector<std::string>{"track", "IN/dump-truncated", "--x-min", "nan"}})
    out.push_back({args, 64, {args[args.size() - 2], "is not a finite number"}});
  out.push_back({{"simulate", "--out", "OUT/sim", "--frames", "100000"}, 64, {"--frames"}});
  out.push_back({{"bake"}, 64, {"mesh is required"}});
  out.push_back({{"no-such-command"}, 64, {"A subcommand is required"}});
  return out;
}

std::string expand(std::string s, const fs::path& in, const fs::path& out) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"IN/", in.string() + "/"},
                                 std::pair<std::string, std::string>{"OUT/", out.string() + "/"}})
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
      s.replace(p, from.size(), to);
  if (s == "IN") s = in.string();
  return s;
}

TEST_F(BadInput, EveryRowFailsCleanly) {
  const fs::path samples = fs::path(MIMIC_SAMPLES_DIR) / "meshes" / "man.off";
  const bool have_body = fs::exists(samples);
  int row_no = 0;
  long peak = 0;
  for (const Row& row : rows()) {
    ++row_no;
    const bool simulates = row.args[0] == "simulate" && row.status != 64 && row.status != 73;
    if (simulates && !have_body) continue;  // the simulator's default body is a sample mesh
    const fs::path out = root_ / fmt::format("out-{}", row_no);
    fs::remove_all(out);
    fs::create_directories(out);
    std::vector<std::string> args;
    for (const std::string& a : row.args) args.push_back(expand(a, in_, out));
    const std::string line = fmt::format("row {}: mimic {}", row_no, fmt::join(args, " "));
    for (const bool limited : {false, true}) {
      if (limited && kSanitized) continue;
      const ChildRun r = run_tool(args, limited);
      const std::string what = line + (limited ? " (under RLIMIT_AS)" : "") + "\n" + r.output;
      EXPECT_EQ(r.status, row.status) << what;
      for (const std::string& e : row.expect)
        EXPECT_NE(r.output.find(expand(e, in_, out)), std::string::npos)
            << "expected '" << expand(e, in_, out) << "' in the message of " << what;
      EXPECT_EQ(r.output.find("internal error"), std::string::npos) << what;
      if (!limited) {
        EXPECT_LT(r.max_rss_kb, kMaxRssKb) << what;
        peak = std::max(peak, r.max_rss_kb);
      }
      EXPECT_TRUE(fs::is_empty(out)) << "wrote into the output folder: " << what;
      EXPECT_EQ(snapshot(), snapshot_) << "changed an input: " << what;
      EXPECT_TRUE(fs::exists("/dev/null") && fs::is_character_file("/dev/null")) << what;
    }
    fs::remove_all(out);
  }
  if (!have_body) std::printf("simulate's bad-clip rows skipped: no %s\n", samples.c_str());
  std::printf("%d rows; the highest peak resident memory %.1f MB\n", row_no,
              static_cast<double>(peak) / 1024.0);
}

}  // namespace
