#pragma once
// Vertex normals of a triangle mesh: the area-weighted sum of the incident face normals
// (cross products, not normalized before summing), normalized. Used for the rest normals the GPU
// blend transforms, and on the CPU path after blend_vertices.
//   positions  #V by 3 floats, row-major
//   faces      #F by 3 vertex indices, counter-clockwise seen from outside
//   normals    #V by 3 output, unit length (a vertex on no face, or only on degenerate faces,
//              gets (0, 0, 1))
#include <cstdint>
#include <span>

namespace mimic::render {

void vertex_normals(std::span<const float> positions, std::span<const std::int32_t> faces,
                    std::span<float> normals);

}  // namespace mimic::render
