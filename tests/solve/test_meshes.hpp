#pragma once
// Small closed meshes for the solver tests, made here so the fast tests need no sample data.
#include <filesystem>
#include <string>

#include "firmware/geometry/mesh.hpp"

namespace mimic::testing {

// An icosphere (`subdivisions` midpoint steps) stretched to an ellipsoid with semi-axes
// (3, 1, 1): a limb-like shape with two extremities along x.
geometry::TriMesh elongated_sphere(int subdivisions);

// <build>/samples/meshes/<name>.off, or empty when the samples were not fetched.
std::filesystem::path sample_mesh(const std::string& name);

}  // namespace mimic::testing
