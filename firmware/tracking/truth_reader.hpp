#pragma once
// truth.csv (version 2, firmware/simulate/truth_csv.hpp: the one reader, which checks every line)
// as the fit's measures want it (`mimic track --truth`, tests/tracking): the rows grouped by
// frame, one TruthPerson per row. Every bad line is the simulator reader's Error (file:line, the
// column and what was expected).
#include <filesystem>
#include <span>
#include <vector>

#include "firmware/simulate/truth_csv.hpp"
#include "firmware/tracking/track_metrics.hpp"

namespace mimic::tracking {

// rows: in the file's order (frames ascending, persons ascending within a frame).
std::vector<TruthFrame> truth_frames(std::span<const simulate::TruthRow> rows);

std::vector<TruthFrame> read_truth_csv(const std::filesystem::path& path);

}  // namespace mimic::tracking
