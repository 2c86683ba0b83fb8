#include "firmware/tracking/truth_reader.hpp"

namespace mimic::tracking {

std::vector<TruthFrame> truth_frames(std::span<const simulate::TruthRow> rows) {
  std::vector<TruthFrame> out;
  for (const simulate::TruthRow& row : rows) {
    if (out.empty() || out.back().frame != row.frame) out.push_back(TruthFrame{row.frame, {}});
    TruthPerson p;
    p.person = row.person;
    p.in_view = row.in_view;
    p.position = row.joints;
    p.visible = row.visible;
    out.back().people.push_back(p);
  }
  return out;
}

std::vector<TruthFrame> read_truth_csv(const std::filesystem::path& path) {
  return truth_frames(simulate::read_truth_csv(path));
}

}  // namespace mimic::tracking
