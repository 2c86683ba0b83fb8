#pragma once
// GLSL ES 3.00 sources of the renderer's passes (shaders.cpp): background gradient, floor with a
// soft contact shade, the character (GPU blend or CPU-blended positions; also drawn flattened to
// the floor as its shadow), and the shadow darkening pass.
#include <string>

namespace mimic::render::shaders {

// blend_groups: G uvec4 slot attributes (skin_attributes.hpp) for the GPU vertex blend
// (X = W R, Eq. 8, in the vertex shader); 0 for positions and normals blended on the CPU.
std::string character_vertex(int blend_groups);
std::string character_fragment();

std::string background_vertex();  // a full-screen triangle
std::string background_fragment();
std::string floor_vertex();
std::string floor_fragment();
std::string darken_fragment();  // with background_vertex

}  // namespace mimic::render::shaders
