// The main() of every benchmark suite: Google Benchmark's, after the restart the mimic tool makes
// (firmware/core/huge_pages.hpp), so that the figures are those an installer sees.
#include <benchmark/benchmark.h>

#include "firmware/core/huge_pages.hpp"

int main(int argc, char** argv) {
  mimic::restart_with_huge_page_heap(argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
