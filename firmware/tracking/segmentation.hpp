#pragma once
// People in a frame: the grid cells that are neither background nor floor, split into
// depth-connected blobs (neighbouring cells whose depths differ by less than a jump, so a
// passer-by in front of the visitor is a blob of their own), the blobs grouped into people (the
// pieces of one body cut apart by something in front belong together) and the groups that are
// shaped like a person kept.
//
// A person: at least min_area_m2 of surface, at most max_width_mm across and max_depth_mm deep,
// reaching min_top_mm above the floor and down towards the floor (or cut by the bottom edge);
// without a floor in view, min_extent_mm from top to bottom; cut by the image's top edge (someone
// close), min_cut_extent_mm; cut by the bottom edge with no floor in view (a sensor at desk
// height), min_cut_extent_mm with a head on top (the top fifth narrower than the chest). Furniture
// lower than a child (chairs, boxes, desks) is not one; the floor frame makes those tests metric,
// so they hold at any camera height and tilt.
//
// A group too large for a person (a wall, or a person leaning on a wall before the wall is known
// as background) is searched for a plane holding most of it (RANSAC); its cells are taken off and
// the rest segmented again: what stood against the wall comes out on its own. Two groups at the
// same distance with something nearer filling the image between them are one body cut apart by
// what stands in front of it.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "firmware/tracking/depth_grid.hpp"
#include "firmware/tracking/floor.hpp"

namespace mimic::tracking {

inline constexpr int kMaxPeople = 8;

struct SegmentationOptions {
  double floor_margin_mm = 40;  // cells lower than this over the floor are floor (plus noise)
  double min_depth_mm = 400, max_depth_mm = 4700;
  double jump_mm = 120;         // neighbours further apart in depth than max(jump, jump_fraction z)
  double jump_fraction = 0.06;  // belong to different blobs
  double group_distance_mm = 350;  // blobs whose floor positions are this close are one person
  double min_area_m2 = 0.10;
  double min_piece_area_m2 = 0.006;  // smaller blobs are noise unless they sit on a person
  double min_top_mm = 1000;          // a child of 1.2 m, slouching; higher than chairs and boxes
  double min_extent_mm = 1000;       // without a floor: top to bottom
  double min_cut_extent_mm = 400;    // cut by the top or (no floor) bottom edge: top to bottom
  double max_bottom_mm = 700;
  double max_width_mm = 2400;  // arms spread
  double max_depth_mm_extent = 1500;
  double plane_share = 0.4;  // a plane holding this share of an oversized group is peeled off
  int peel_passes = 2;
};

// One segmented person (or person-like group).
struct PersonBlob {
  int cells = 0;
  double area_m2 = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();        // camera mm
  Eigen::Vector3d floor_position = Eigen::Vector3d::Zero();  // floor frame mm (y: mean height)
  double top_mm = 0, bottom_mm = 0;                          // over the floor (no floor: camera y)
  double min_z = 0, max_z = 0;                               // depth range, mm
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;                        // cell bounding box (inclusive)
  bool cut_left = false, cut_right = false, cut_top = false, cut_bottom = false;  // by the image
};

struct Segmentation {
  std::vector<std::int32_t> blob;    // kGridCells: the cell's blob, -1 none
  std::vector<std::uint8_t> person;  // kGridCells: 0 none, k + 1 for people[k]
  int person_count = 0;
  std::array<PersonBlob, kMaxPeople> people;
  int peeled_cells = 0;  // cells taken off as planes (walls) this frame

  // Scratch reused from frame to frame.
  struct BlobStats {
    int cells = 0;
    double area = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector3d floor_sum = Eigen::Vector3d::Zero();
    double top = -1e18, bottom = 1e18, min_z = 1e18, max_z = -1e18;
    double x_min = 1e18, x_max = -1e18, f_min = 1e18, f_max = -1e18;
    int u0 = 1 << 30, v0 = 1 << 30, u1 = -1, v1 = -1;
    int group = -1;
  };
  struct GroupStats {
    double area = 0;
    Eigen::Vector3d floor_sum = Eigen::Vector3d::Zero();  // area-weighted floor positions
    double top = -1e18, bottom = 1e18, x_min = 1e18, x_max = -1e18, f_min = 1e18, f_max = -1e18;
    PersonBlob blob;
    bool person = false, oversized = false;
  };
  static constexpr int kMaxGroups = 32;
  std::array<GroupStats, kMaxGroups> groups;
  int group_count = 0;
  std::vector<std::uint8_t> candidate;  // kGridCells
  std::vector<std::int32_t> parent;     // union-find over cells
  std::vector<BlobStats> stats;
  std::vector<std::int32_t> order;
  std::vector<std::int32_t> members;  // cells of one group
};

void make_segmentation(Segmentation& s);

// Segments people from this frame's foreground cells (kGridCells, nonzero = foreground).
void segment_people(const DepthGrid& grid, const std::optional<FloorFrame>& floor,
                    std::span<const std::uint8_t> foreground, const SegmentationOptions& options,
                    Segmentation& out);

}  // namespace mimic::tracking
