#pragma once
// Shared by the render tests and benchmarks: sample meshes, a hand-made blend skin (bands along
// the up axis, two slots a vertex) with a bending pose, and golden-image checks.
//
// Golden images live in tests/render/golden/. To regenerate them after an intended change of the
// look: MIMIC_UPDATE_GOLDEN=1 ctest -R Golden (from the build dir), then look at the PNGs and
// commit them. Every golden test also writes what it rendered to <build>/render-output/.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "firmware/deform/blend.hpp"
#include "firmware/render/image.hpp"
#include "firmware/render/image_compare.hpp"
#include "firmware/render/renderer.hpp"

namespace mimic::render::testing {

// A mesh with its blend skin; the skin's spans point into the vectors here.
struct SkinnedMesh {
  std::vector<float> rest;           // #V by 3
  std::vector<std::int32_t> faces;   // #F by 3
  std::vector<std::uint16_t> index;  // #V by K
  std::vector<float> weight;         // #V by K
  int slots = 0;
  int transforms = 0;
  Eigen::Vector3f up = Eigen::Vector3f::UnitY();

  deform::BlendSkin skin() const;
  Character character() const { return Character{skin(), faces}; }
};

// <samples>/meshes/NAME.off, or "" when the samples are not there.
std::filesystem::path sample_mesh(const std::string& name);

// A bands skin: `bands` transforms spaced along `up`; each vertex blends the two bands around
// its height linearly (K = 2, or 2 + pad zero-weight slots, to exercise several attributes).
SkinnedMesh band_skin(const std::filesystem::path& off, const Eigen::Vector3f& up, int bands,
                      int pad_slots = 0);
// A generated capsule-like body (a bent tube with a head): needs no sample data.
SkinnedMesh generated_figure(int bands);

// Identity transforms: T by 12.
std::vector<float> rest_pose(const SkinnedMesh& mesh);
// A bend: band b rotates by `degrees` x b / T about the axis perpendicular to up and the
// viewer, around the height of the band, chained so the body curves smoothly.
std::vector<float> bend_pose(const SkinnedMesh& mesh, float degrees);

// Compares `image` with tests/render/golden/NAME.png (golden/softpipe/NAME.png when
// GALLIUM_DRIVER=softpipe: each rasterizer has its own goldens) within `tolerance`; with
// MIMIC_UPDATE_GOLDEN=1 in the environment, rewrites the golden instead. Writes the image to
// <build>/render-output/NAME.png either way. Returns a message for a failed check, or "".
std::string check_golden(const std::string& name, const Image& image,
                         const ImageTolerance& tolerance = {});

// Saves to <build>/render-output/NAME.png (for looking at).
void save_output(const std::string& name, const Image& image);

}  // namespace mimic::render::testing
