#pragma once
// A heap for the host tools' big, short-lived working sets: backed by transparent huge pages, and
// keeping the memory it has.
//
// The bake of a 100k-vertex character touches some hundred megabytes once or twice (the sparse
// factor, the Lanczos basis, the solvers' dense accumulators). Each fresh 4 KB page costs a page
// fault, and on the VMs and laptops the installer uses those faults were a large part of the
// bake's time. glibc backs its heap with transparent huge pages (madvise) when the tunable
// glibc.malloc.hugetlb=1 is set; and by default it gives every block over a few megabytes back to
// the kernel when it is freed, so the next phase faults the same amount in again (bench_bake and
// docs/architecture.md have the figures). Tunables are read only when a process starts. So a host
// tool calls this first thing in main(): it sets the tunables (huge pages, mmap threshold 32 MB, no
// trimming, one arena) and restarts the same program once (exec of /proc/self/exe, same arguments).
// It does nothing when glibc.malloc.hugetlb is already set, when MIMIC_NO_HUGE_PAGES is set, under
// a sanitizer (which brings its own allocator), or when the restart cannot happen (then the program
// simply goes on as it is).
//
// Not for the daemon: its frame loop allocates nothing, and systemd sets its environment.
namespace mimic {

// What the restart appends to GLIBC_TUNABLES. Huge pages, and a heap that keeps what it was given:
// blocks up to 32 MB come from the heap rather than from fresh mmaps, the heap is not trimmed back
// to the kernel (64 MB of slack when it grows), and the tool's few threads share the one heap, so
// memory freed by one phase is what the next phase gets, already faulted in.
inline constexpr const char* kHeapTunables =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:"
    "glibc.malloc.trim_threshold=4294967295:glibc.malloc.top_pad=67108864:"
    "glibc.malloc.arena_max=1";

void restart_with_huge_page_heap(char** argv);

}  // namespace mimic
