#pragma once
// What mimic reads and writes, and where it may: the size limit of each kind of input (checked
// before a byte is read), the output policy (a regular file or a new path, never a device, a FIFO
// or one of the inputs) and the free space a long write needs. One policy for the tool and the
// daemon; the readers and write_file_atomic (core/atomic_file.hpp) apply it.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace mimic {

// The largest input of each kind, in bytes: far above any real one (the largest sample mesh is
// 30 MB, a 10-minute 120 Hz BVH about 10 MB), far below what would exhaust a board's or a laptop's
// memory.
namespace input_limit {
inline constexpr std::uintmax_t mesh = std::uintmax_t{1} << 30;     // OBJ/PLY/OFF/glTF/...
inline constexpr std::uintmax_t config = std::uintmax_t{1} << 20;   // one TOML file
inline constexpr std::uintmax_t motion = std::uintmax_t{32} << 20;  // a BVH clip (parsed as tokens)
inline constexpr std::uintmax_t table = std::uintmax_t{256} << 20;  // truth.csv, vertex lists
inline constexpr std::uintmax_t image = std::uintmax_t{256} << 20;  // a PNG
inline constexpr std::uintmax_t model = std::uintmax_t{1} << 30;    // a tracker forest
inline constexpr std::uintmax_t dump_index = std::uintmax_t{64} << 20;  // a fakenect INDEX.txt
inline constexpr std::uintmax_t dump_frame = std::uintmax_t{4} << 20;   // one fakenect frame
inline constexpr std::uintmax_t cache = std::uintmax_t{4} << 30;        // a baked cache
inline constexpr std::uintmax_t any = std::uintmax_t{4} << 30;          // read_file's bound
}  // namespace input_limit

// "a directory", "a FIFO", "a character device", ... for a stat() mode (messages).
const char* file_type_name(unsigned mode);

// What a path is, for messages: "does not exist", "is a directory", "is a character device",
// "is a regular file", ... (following symbolic links).
std::string what_is(const std::filesystem::path& path);

// Checks that `path` is a regular file (following symbolic links) of at most max_bytes and
// returns its size: for inputs a library opens itself (assimp). Throws mimic::Error naming the
// path and what it is instead (ErrorKind::no_input; ErrorKind::data when too large).
std::uintmax_t check_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes);
// The same checks on what stat() or fstat() said of `path` (st_mode, st_size): for a reader that
// opened the file first, so that it checks the file it reads.
std::uintmax_t check_input_stat(const std::filesystem::path& path, unsigned mode,
                                std::intmax_t size, std::uintmax_t max_bytes);

// The output policy: `out` is a new path in an existing folder, or an existing regular file that
// is none of `inputs` (compared by device and inode, so a link or another spelling is caught);
// never a device, FIFO, socket or directory (rename() over them would replace the node). Throws
// mimic::Error (ErrorKind::cannot_create) naming `out` and the reason.
void check_output_file(const std::filesystem::path& out,
                       std::span<const std::filesystem::path> inputs = {});

// Same for an output folder (a recording, frames): a new path or an existing directory that is
// none of the inputs. (Inputs inside it are not refused: the files a command writes there have
// names of their own, and each goes through write_file_atomic.)
void check_output_dir(const std::filesystem::path& out,
                      std::span<const std::filesystem::path> inputs = {});

// Refuses (ErrorKind::io) a write of about `bytes` at `target` (a file or folder, existing or
// not) when its filesystem has less free space than that plus a margin (statvfs).
void check_free_space(const std::filesystem::path& target, std::uintmax_t bytes);

}  // namespace mimic
