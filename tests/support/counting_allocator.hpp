#pragma once
// Counting the heap allocations a piece of code makes, for the tests that require none (a frame
// of the scene, Tracker::track). A test binary that links mimic_counting_allocator
// (tests/CMakeLists.txt) has the C allocator's entry points (malloc, calloc, realloc, the aligned
// ones) replaced by counting ones that hand on to glibc's own (__libc_malloc ...); operator new,
// std::vector and Eigen all reach them. Replacing those, rather than operator new and delete,
// keeps every new/delete pair matched (GCC's -Wmismatched-new-delete) and sees C code too.
// Not for the sanitizer builds, which own the allocator (the CMake target does not exist there).
namespace mimic::test {

// Counts the allocations made while it lives (one at a time).
class CountingAllocations {
 public:
  CountingAllocations();
  ~CountingAllocations();
  CountingAllocations(const CountingAllocations&) = delete;
  CountingAllocations& operator=(const CountingAllocations&) = delete;
  long allocations() const;
};

}  // namespace mimic::test
