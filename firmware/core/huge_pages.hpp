#pragma once
// A heap backed by transparent huge pages for the host tools' big, short-lived working sets.
//
// The bake of a 100k-vertex character touches some hundred megabytes once or twice (the sparse
// factor, the Lanczos basis, the solvers' dense accumulators). Each fresh 4 KB page costs a page
// fault, and on the VMs and laptops the installer uses those faults were a fifth of the bake's
// time. glibc backs its heap with transparent huge pages (madvise) when the tunable
// glibc.malloc.hugetlb=1 is set, but it reads tunables only when a process starts. So a host tool
// calls this first thing in main(): it sets the tunable and restarts the same program once (exec
// of /proc/self/exe, same arguments). It does nothing when the tunable is already set, when
// MIMIC_NO_HUGE_PAGES is set, under a sanitizer (which brings its own allocator), or when the
// restart cannot happen (then the program simply goes on as it is).
//
// Not for the daemon: its frame loop allocates nothing, and systemd sets its environment.
namespace mimic {

void restart_with_huge_page_heap(char** argv);

}  // namespace mimic
