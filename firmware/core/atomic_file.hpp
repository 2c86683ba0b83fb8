#pragma once
// Files written so that a reader never sees half of one: write to a temporary file beside the
// target, fsync it, rename it over the target, fsync the directory.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string_view>

namespace mimic {

// Writes `bytes` to `path` atomically. Throws mimic::Error naming the path on any failure, and
// leaves neither a partial target nor the temporary file behind.
void write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes);
void write_file_atomic(const std::filesystem::path& path, std::string_view text);

// Streams through `fill`, which gets the open file descriptor of the temporary file and writes
// into it (e.g. libpng); the same guarantees as above.
void write_file_atomic(const std::filesystem::path& path, const std::function<void(int fd)>& fill);

// Reads a whole input file of any kind (read_regular_file with input_limit::any); throws
// mimic::Error naming it when it cannot. Prefer read_regular_file with the limit of its kind.
std::string read_file(const std::filesystem::path& path);

// Reads a whole input file that must be a regular file (not a FIFO, device, socket or directory:
// those could block or never end) of at most max_bytes, reading no more than that even when the
// file grows meanwhile. Throws mimic::Error naming the path and what was wrong.
std::string read_regular_file(const std::filesystem::path& path, std::uintmax_t max_bytes);

// The same checks, but returns only the first head_bytes (fewer when the file is shorter): for a
// header to check before a library reads the whole file.
std::string read_regular_file_head(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                   std::size_t head_bytes);

}  // namespace mimic
