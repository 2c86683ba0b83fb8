#pragma once
// GLSL ES 3.00 sources of the renderer's passes (shaders.cpp): the GPU blend (transform
// feedback), the character (blended positions; also drawn flattened to the floor as its shadow),
// and the backdrop (background gradient and floor with a soft contact shade, in one pass).
#include <string>

namespace mimic::render::shaders {

// The GPU vertex blend (X = W R, Eq. 8) as a transform-feedback pass: from the rest position
// and G uvec4 slot attributes (skin_attributes.hpp) to tf_position.
std::string blend_vertex(int blend_groups);
// The second transform-feedback pass: tf_normal of each vertex from the blended positions.
std::string normal_vertex();
// The character drawn from blended positions and normals (either path; also the shadow).
std::string character_vertex();
std::string character_fragment();

std::string background_vertex();  // a full-screen triangle
std::string backdrop_fragment();  // gradient and floor, with background_vertex
std::string null_fragment();      // for the blend pass, which rasterizes nothing
std::string overlay_vertex();     // a screen rectangle (u_rect) from gl_VertexID, a strip of 4
std::string overlay_fragment();   // an image texture (top row first), times u_opacity

}  // namespace mimic::render::shaders
