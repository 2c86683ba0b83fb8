#include "firmware/tracking/segmentation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <Eigen/Geometry>

#include "firmware/tracking/background.hpp"

namespace mimic::tracking {
namespace {

using Index = std::size_t;
using GroupStats = Segmentation::GroupStats;
using BlobStats = Segmentation::BlobStats;

std::int32_t find_root(std::vector<std::int32_t>& parent, std::int32_t c) {
  while (parent[static_cast<Index>(c)] != c) {
    const std::int32_t up = parent[static_cast<Index>(parent[static_cast<Index>(c)])];
    parent[static_cast<Index>(c)] = up;  // path halving
    c = up;
  }
  return c;
}

void unite(std::vector<std::int32_t>& parent, std::int32_t a, std::int32_t b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a == b) return;
  if (a < b) std::swap(a, b);
  parent[static_cast<Index>(a)] = b;  // the smaller index is the root: deterministic
}

Eigen::Vector3d floor_point(const std::optional<FloorFrame>& floor, const Eigen::Vector3d& p) {
  return floor ? floor->to_floor(p) : Eigen::Vector3d(p.x(), p.y(), p.z());
}

// Depth-connected blobs of the candidate cells (8-neighbourhood) and their statistics.
void find_blobs(const DepthGrid& grid, const std::optional<FloorFrame>& floor,
                const SegmentationOptions& o, Segmentation& s) {
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c)
    s.parent[c] = s.candidate[c] ? static_cast<std::int32_t>(c) : -1;
  const auto joined = [&](Index a, Index b) {
    if (s.parent[b] < 0) return false;
    const double za = grid.z[a], zb = grid.z[b];
    return std::abs(za - zb) < std::max(o.jump_mm, o.jump_fraction * std::min(za, zb));
  };
  for (int v = 0; v < kGridHeight; ++v)
    for (int u = 0; u < kGridWidth; ++u) {
      const Index c = static_cast<Index>(v * kGridWidth + u);
      if (s.parent[c] < 0) continue;
      for (const auto& [du, dv] : {std::pair{-1, 0}, {-1, -1}, {0, -1}, {1, -1}}) {
        const int nu = u + du, nv = v + dv;
        if (nu < 0 || nu >= kGridWidth || nv < 0) continue;
        const Index n = static_cast<Index>(nv * kGridWidth + nu);
        if (joined(c, n))
          unite(s.parent, static_cast<std::int32_t>(c), static_cast<std::int32_t>(n));
      }
    }
  const double focal = 0.5 * (grid.intrinsics.fx + grid.intrinsics.fy);
  s.stats.clear();
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
    if (s.parent[c] < 0) {
      s.blob[c] = -1;
      continue;
    }
    const std::int32_t root = find_root(s.parent, static_cast<std::int32_t>(c));
    std::int32_t id;
    if (root == static_cast<std::int32_t>(c)) {
      id = static_cast<std::int32_t>(s.stats.size());
      s.stats.emplace_back();
    } else {
      id = s.blob[static_cast<Index>(root)];  // a root is its blob's first cell in scan order
    }
    s.blob[c] = id;
    BlobStats& b = s.stats[static_cast<Index>(id)];
    const Eigen::Vector3d p = grid.point[c].cast<double>();
    const double side = kGridStep * p.z() / focal;
    const double area = side * side * 1e-6;
    const Eigen::Vector3d q = floor_point(floor, p);
    const int u = static_cast<int>(c % kGridWidth), v = static_cast<int>(c / kGridWidth);
    b.cells += 1;
    b.area += area;
    b.sum += p;
    b.floor_sum += area * q;
    b.top = std::max(b.top, q.y());
    b.bottom = std::min(b.bottom, q.y());
    b.min_z = std::min(b.min_z, p.z());
    b.max_z = std::max(b.max_z, p.z());
    b.x_min = std::min(b.x_min, q.x());
    b.x_max = std::max(b.x_max, q.x());
    b.f_min = std::min(b.f_min, q.z());
    b.f_max = std::max(b.f_max, q.z());
    b.u0 = std::min(b.u0, u);
    b.v0 = std::min(b.v0, v);
    b.u1 = std::max(b.u1, u);
    b.v1 = std::max(b.v1, v);
  }
}

void add_blob(GroupStats& G, const BlobStats& b) {
  PersonBlob& P = G.blob;
  if (G.area == 0) {
    P.u0 = b.u0, P.v0 = b.v0, P.u1 = b.u1, P.v1 = b.v1;
    P.min_z = b.min_z, P.max_z = b.max_z;
  }
  G.area += b.area;
  G.floor_sum += b.floor_sum;
  G.top = std::max(G.top, b.top);
  G.bottom = std::min(G.bottom, b.bottom);
  G.x_min = std::min(G.x_min, b.x_min);
  G.x_max = std::max(G.x_max, b.x_max);
  G.f_min = std::min(G.f_min, b.f_min);
  G.f_max = std::max(G.f_max, b.f_max);
  P.cells += b.cells;
  P.area_m2 += b.area;
  P.centroid += b.sum;
  P.u0 = std::min(P.u0, b.u0), P.v0 = std::min(P.v0, b.v0);
  P.u1 = std::max(P.u1, b.u1), P.v1 = std::max(P.v1, b.v1);
  P.min_z = std::min(P.min_z, b.min_z), P.max_z = std::max(P.max_z, b.max_z);
}

// Groups blobs into people, largest first: a big blob joins the group whose floor position is
// near its own (the halves of a body cut by someone in front), or starts one; a small piece (a
// forearm in front of the chest, a hand) joins the group whose box holds it.
void group_blobs(const SegmentationOptions& o, Segmentation& s) {
  s.order.clear();
  for (Index b = 0; b < s.stats.size(); ++b)
    if (s.stats[b].area >= o.min_piece_area_m2) s.order.push_back(static_cast<std::int32_t>(b));
  std::sort(s.order.begin(), s.order.end(), [&](std::int32_t a, std::int32_t b) {
    const double da = s.stats[static_cast<Index>(a)].area, db = s.stats[static_cast<Index>(b)].area;
    return da != db ? da > db : a < b;
  });
  s.group_count = 0;
  for (const std::int32_t id : s.order) {
    BlobStats& b = s.stats[static_cast<Index>(id)];
    const Eigen::Vector3d centre = b.floor_sum / b.area;
    const bool piece = b.area < 0.5 * o.min_area_m2;
    int best = -1;
    double best_distance = 1e18;
    for (int g = 0; g < s.group_count; ++g) {
      const GroupStats& G = s.groups[static_cast<Index>(g)];
      const Eigen::Vector3d d = centre - G.floor_sum / G.area;
      const double distance = std::hypot(d.x(), d.z());
      if (piece) {
        // Within reach of the body: a hand held out in front is up to half a metre nearer.
        constexpr double kReach = 250, kReachForward = 500;
        const bool inside = centre.x() > G.x_min - kReach && centre.x() < G.x_max + kReach &&
                            centre.z() > G.f_min - kReachForward && centre.z() < G.f_max + kReach &&
                            centre.y() > G.bottom - kReach && centre.y() < G.top + kReach;
        if (!inside) continue;
      } else if (distance > o.group_distance_mm) {
        continue;
      }
      if (distance < best_distance) best_distance = distance, best = g;
    }
    if (best < 0) {
      if (piece || s.group_count == Segmentation::kMaxGroups) {
        b.group = -1;
        continue;
      }
      best = s.group_count++;
      s.groups[static_cast<Index>(best)] = GroupStats{};
    }
    add_blob(s.groups[static_cast<Index>(best)], b);
    b.group = best;
  }
  for (Index b = 0; b < s.stats.size(); ++b)
    if (s.stats[b].area < o.min_piece_area_m2) s.stats[b].group = -1;
}

// Two groups at the same distance whose gap in the image is filled by something nearer are one
// body cut by what stands in front of it (a passer-by, a pillar, a table before the legs).
bool cut_apart(const DepthGrid& grid, const GroupStats& a, const GroupStats& b) {
  constexpr double kSameDistanceMm = 400, kMaxGapMm = 900, kNearerMm = 150;
  const Eigen::Vector3d ca = a.floor_sum / a.area, cb = b.floor_sum / b.area;
  if (std::abs(ca.z() - cb.z()) > kSameDistanceMm) return false;
  const PersonBlob& A = a.blob;
  const PersonBlob& B = b.blob;
  int u0, u1, v0, v1;  // the gap, cells, inclusive
  if (A.u1 < B.u0 || B.u1 < A.u0) {
    const double gap = std::max(b.x_min - a.x_max, a.x_min - b.x_max);
    if (gap > kMaxGapMm) return false;
    u0 = std::min(A.u1, B.u1) + 1, u1 = std::max(A.u0, B.u0) - 1;
    v0 = std::max(A.v0, B.v0), v1 = std::min(A.v1, B.v1);
  } else if (A.v1 < B.v0 || B.v1 < A.v0) {
    const double gap = std::max(b.bottom - a.top, a.bottom - b.top);
    if (gap > kMaxGapMm) return false;
    v0 = std::min(A.v1, B.v1) + 1, v1 = std::max(A.v0, B.v0) - 1;
    u0 = std::max(A.u0, B.u0), u1 = std::min(A.u1, B.u1);
  } else {
    return false;  // boxes overlap: the grouping by floor position decided already
  }
  if (u0 > u1 || v0 > v1) return u0 == u1 + 1 || v0 == v1 + 1;  // touching boxes, no gap
  const double nearer_than = std::min(A.min_z, B.min_z) - kNearerMm;
  int nearer = 0, total = 0;
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::uint16_t z = grid.z[static_cast<Index>(v * kGridWidth + u)];
      ++total;
      nearer += z != 0 && z < nearer_than;
    }
  return nearer >= 0.6 * total;
}

void merge_cut_groups(const DepthGrid& grid, Segmentation& s) {
  for (int a = 0; a < s.group_count; ++a)
    for (int b = a + 1; b < s.group_count; ++b) {
      GroupStats& A = s.groups[static_cast<Index>(a)];
      GroupStats& B = s.groups[static_cast<Index>(b)];
      if (B.area == 0 || A.area == 0 || !cut_apart(grid, A, B)) continue;
      for (BlobStats& blob : s.stats)
        if (blob.group == b) {
          add_blob(A, blob);
          blob.group = a;
        }
      B = GroupStats{};
    }
}

// Whether a group's top is a head above shoulders: the top fifth of its height holds less than
// half the area of the band from 35 to 60 % down (a desk's or a cabinet's top is as wide as the
// rest of it; raised hands beside a head are small too).
bool head_on_top(const DepthGrid& grid, const std::optional<FloorFrame>& floor, int g,
                 const GroupStats& G, const Segmentation& s) {
  const double extent = G.top - G.bottom;
  double top = 0, middle = 0;
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
    const std::int32_t b = s.blob[c];
    if (b < 0 || s.stats[static_cast<Index>(b)].group != g) continue;
    const Eigen::Vector3d p = grid.point[c].cast<double>();
    const double down = (G.top - floor_point(floor, p).y()) / extent;
    const double area = p.z() * p.z();  // proportional to the cell's area
    if (down < 0.2) top += area;
    if (down > 0.35 && down < 0.6) middle += area;
  }
  return top < 0.5 * middle;
}

void judge_groups(const DepthGrid& grid, const std::optional<FloorFrame>& floor,
                  const SegmentationOptions& o, Segmentation& s) {
  for (int g = 0; g < s.group_count; ++g) {
    GroupStats& G = s.groups[static_cast<Index>(g)];
    PersonBlob& P = G.blob;
    if (G.area == 0) {  // merged into another
      G.person = G.oversized = false;
      continue;
    }
    P.centroid /= P.cells;
    P.floor_position = G.floor_sum / G.area;
    P.top_mm = G.top;
    P.bottom_mm = G.bottom;
    P.cut_left = P.u0 == 0;
    P.cut_right = P.u1 == kGridWidth - 1;
    P.cut_top = P.v0 == 0;
    P.cut_bottom = P.v1 == kGridHeight - 1;
    G.oversized = G.x_max - G.x_min > o.max_width_mm || G.f_max - G.f_min > o.max_depth_mm_extent;
    // Tall enough: its top above a child's head over the floor, or (without a floor) a body's
    // height from top to bottom; a body cut by the image's top edge (someone close) only needs
    // to show a torso's worth, and one cut by the bottom edge with no floor in view (the sensor
    // at a desk) a torso with a head on it.
    const double extent = G.top - G.bottom;
    bool tall = floor ? G.top >= o.min_top_mm : extent >= o.min_extent_mm;
    if (!tall && P.cut_top) tall = extent >= o.min_cut_extent_mm;
    if (!tall && !floor && P.cut_bottom && extent >= o.min_cut_extent_mm && G.area >= o.min_area_m2)
      tall = head_on_top(grid, floor, g, G, s);
    G.person = G.area >= o.min_area_m2 && !G.oversized && tall;
    if (floor) G.person = G.person && (G.bottom <= o.max_bottom_mm || P.cut_bottom);
  }
}

// A plane through most of an oversized group (RANSAC over its cells, deterministic): its cells
// stop being candidates. Returns how many were taken off.
int peel_plane(const DepthGrid& grid, const SegmentationOptions& o, int group, Segmentation& s) {
  s.members.clear();
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
    const std::int32_t b = s.blob[c];
    if (b >= 0 && s.stats[static_cast<Index>(b)].group == group)
      s.members.push_back(static_cast<std::int32_t>(c));
  }
  const Index n = s.members.size();
  if (n < 50) return 0;
  const auto point = [&](Index k) {
    return grid.point[static_cast<Index>(s.members[k])].cast<double>();
  };
  const auto near = [&](const Eigen::Vector3d& normal, double d, const Eigen::Vector3d& p) {
    return std::abs(normal.dot(p) - d) < 0.6 * depth_tolerance_mm(p.z(), 30);
  };
  std::uint64_t rng = 0x9e3779b97f4a7c15ULL;
  const auto next = [&]() {
    rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
    return static_cast<Index>(rng % n);
  };
  Eigen::Vector3d best_n = Eigen::Vector3d::Zero();
  double best_d = 0;
  Index best_count = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d a = point(next()), b = point(next()), c = point(next());
    Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-6 * (b - a).norm() * (c - a).norm() + 1e-9) continue;
    normal.normalize();
    const double d = normal.dot(a);
    Index count = 0;
    for (Index k = 0; k < n; k += 4) count += near(normal, d, point(k));
    if (count > best_count) best_count = count, best_n = normal, best_d = d;
  }
  if (4 * best_count < static_cast<Index>(o.plane_share * static_cast<double>(n))) return 0;
  int peeled = 0;
  for (Index k = 0; k < n; ++k)
    if (near(best_n, best_d, point(k))) {
      s.candidate[static_cast<Index>(s.members[k])] = 0;
      ++peeled;
    }
  return peeled;
}

}  // namespace

void make_segmentation(Segmentation& s) {
  s.blob.assign(kGridCells, -1);
  s.person.assign(kGridCells, 0);
  s.candidate.assign(kGridCells, 0);
  s.parent.assign(kGridCells, -1);
  s.stats.clear();
  s.stats.reserve(kGridCells);
  s.order.clear();
  s.order.reserve(kGridCells);
  s.members.clear();
  s.members.reserve(kGridCells);
  s.person_count = 0;
  s.group_count = 0;
}

void segment_people(const DepthGrid& grid, const std::optional<FloorFrame>& floor,
                    std::span<const std::uint8_t> foreground, const SegmentationOptions& o,
                    Segmentation& s) {
  // Candidate cells: foreground, in range, above the floor.
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
    const std::uint16_t z = grid.z[c];
    bool candidate = foreground[c] && z >= o.min_depth_mm && z <= o.max_depth_mm;
    if (candidate && floor)
      candidate = floor->to_floor(grid.point[c].cast<double>()).y() >= o.floor_margin_mm + 0.01 * z;
    s.candidate[c] = candidate;
  }
  s.peeled_cells = 0;
  for (int pass = 0;; ++pass) {
    find_blobs(grid, floor, o, s);
    group_blobs(o, s);
    merge_cut_groups(grid, s);
    judge_groups(grid, floor, o, s);
    if (pass == o.peel_passes) break;
    int peeled = 0;
    for (int g = 0; g < s.group_count; ++g)
      if (s.groups[static_cast<Index>(g)].oversized) peeled += peel_plane(grid, o, g, s);
    if (peeled == 0) break;
    s.peeled_cells += peeled;
  }
  // The people: person-like groups, the largest kMaxPeople in order of area.
  std::array<int, Segmentation::kMaxGroups> candidates{};
  int count = 0;
  for (int g = 0; g < s.group_count; ++g)
    if (s.groups[static_cast<Index>(g)].person) candidates[static_cast<Index>(count++)] = g;
  std::sort(candidates.begin(), candidates.begin() + count, [&](int a, int b) {
    const double da = s.groups[static_cast<Index>(a)].area,
                 db = s.groups[static_cast<Index>(b)].area;
    return da != db ? da > db : a < b;
  });
  std::array<int, Segmentation::kMaxGroups> person_of_group;
  person_of_group.fill(-1);
  s.person_count = std::min(count, kMaxPeople);
  for (int k = 0; k < s.person_count; ++k) {
    const int g = candidates[static_cast<Index>(k)];
    person_of_group[static_cast<Index>(g)] = k;
    s.people[static_cast<Index>(k)] = s.groups[static_cast<Index>(g)].blob;
  }
  for (Index c = 0; c < static_cast<Index>(kGridCells); ++c) {
    const std::int32_t id = s.blob[c];
    int k = -1;
    if (id >= 0) {
      const int g = s.stats[static_cast<Index>(id)].group;
      if (g >= 0) k = person_of_group[static_cast<Index>(g)];
    }
    s.person[c] = static_cast<std::uint8_t>(k + 1);
  }
}

}  // namespace mimic::tracking
