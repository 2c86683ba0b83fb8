#pragma once
// Vertex normals of a triangle mesh: the area-weighted sum of the incident face normals
// (cross products, not normalized before summing), normalized. Used for the rest normals the GPU
// blend transforms, on the CPU path after blend_vertices, and (through vertex_rings) on the GPU
// after its blend pass, so both paths shade the deformed surface alike.
//   positions  #V by 3 floats, row-major
//   faces      #F by 3 vertex indices, counter-clockwise seen from outside
//   normals    #V by 3 output, unit length (a vertex on no face, or only on degenerate faces,
//              gets (0, 0, 1))
#include <cstdint>
#include <span>
#include <vector>

namespace mimic::render {

void vertex_normals(std::span<const float> positions, std::span<const std::int32_t> faces,
                    std::span<float> normals);

// The faces around each vertex, for the GPU normal pass: vertex v's entries are
// corners[2 * (first[v] + i)], corners[2 * (first[v] + i) + 1] for i < count[v], the other two
// corners (b, c) of each face (v, b, c) in its counter-clockwise order, so that the normal is
// normalize(sum cross(p_b - p_v, p_c - p_v)), the same as vertex_normals.
//   first_count  #V by 2 (first entry, entry count)
//   corners      3 #F by 2
struct VertexRings {
  std::vector<std::int32_t> first_count;
  std::vector<std::int32_t> corners;
};
VertexRings vertex_rings(int vertex_count, std::span<const std::int32_t> faces);

}  // namespace mimic::render
