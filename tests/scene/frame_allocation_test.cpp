// A frame allocates nothing: this test binary links the counting allocator
// (tests/support/counting_allocator.hpp: malloc and the rest, which new and Eigen reach), and
// runs a few hundred frames of the whole per-frame path (joint filter, retarget, solve, X = W R on
// the CPU) on two shipped characters with both solver kinds, through a user who is tracked,
// loses joints, leaves, comes back, a switch of preset and of character, and a reset. Zero
// allocations are required. (Not built under the sanitizers, which own the allocator.)
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>
#include <vector>

#include <Eigen/Core>

#include "firmware/deform/blend.hpp"
#include "firmware/scene/scene.hpp"
#include "tests/scene/shipped_character.hpp"
#include "tests/scene/visitor.hpp"
#include "tests/support/counting_allocator.hpp"
#include "tests/support/test_data.hpp"

namespace mimic::scene {
namespace {

namespace fs = std::filesystem;

// Entry i of identity transforms (row-major 3x4 [I | 0] each).
float identity_entry(std::size_t i) {
  const std::size_t k = i % deform::kTransformFloats;
  return (k == 0 || k == 5 || k == 10) ? 1.0f : 0.0f;
}

using Counting = test::CountingAllocations;

// The counter sees what the frame's code could allocate with: new, std::vector, Eigen.
TEST(FrameAllocations, TheCounterSeesEveryKindOfAllocation) {
  long seen[3] = {};
  int* p = nullptr;
  std::vector<double> v;
  Eigen::MatrixXd m;
  {
    Counting counting;
    p = new int(7);
    seen[0] = counting.allocations();
    v.resize(100);
    seen[1] = counting.allocations();
    m = Eigen::MatrixXd::Zero(30, 30);
    seen[2] = counting.allocations();
  }
  EXPECT_EQ(*p + static_cast<int>(v.size()) + static_cast<int>(m.rows()), 137);
  delete p;
  EXPECT_EQ(seen[0], 1);
  EXPECT_EQ(seen[1], 2);
  EXPECT_EQ(seen[2], 3);
}

TEST(FrameAllocations, AFrameAllocatesNothing) {
  for (const char* name : {"cow", "man"})
    if (const std::string missing = test::shipped_samples_missing(name); !missing.empty())
      MIMIC_WITHOUT_TEST_DATA() << missing;
  const std::string folder = "scene/frame-allocation-" + std::to_string(getpid());
  const test::ShippedCharacter cow = test::bake_shipped("cow", {"pegasus", "nod"}, folder);
  const test::ShippedCharacter man = test::bake_shipped("man", {"mirror", "puppet"}, folder);

  for (const deform::SolverKind kind : {deform::SolverKind::arap, deform::SolverKind::paper}) {
    SCOPED_TRACE(std::string(deform::solver_name(kind)));
    SceneOptions options;
    options.solver = kind;
    std::vector<CharacterScene> characters;
    characters.push_back(prepare_character(cow.character, cow.presets, options));
    characters.push_back(prepare_character(man.character, man.presets, options));
    Scene scene = make_scene(std::move(characters));
    // The CPU blend's output, sized once for the largest character.
    std::size_t most = 0;
    for (const CharacterScene& c : scene.characters)
      most = std::max(most, static_cast<std::size_t>(c.cache.vertex_count()) * 3);
    std::vector<float> X(most);
    // The skeletons, made before counting (the tracker hands over one it owns).
    constexpr int kFrames = 400;
    std::vector<Skeleton> skeletons;
    for (int f = 0; f < kFrames; ++f) {
      const double t = f / 30.0;
      Skeleton s = test::waving_visitor(t);
      if (f >= 60 && f < 90) {  // the hands are lost for a second, then eased back
        s.state[static_cast<std::size_t>(index(Joint::HandLeft))] = JointState::NotTracked;
        s.state[static_cast<std::size_t>(index(Joint::HandRight))] = JointState::Inferred;
      }
      if (f >= 120 && f < 170) s.tracked = false;  // the visitor leaves, then a new one comes
      skeletons.push_back(s);
    }

    long allocations = 0;
    double moved = 0;  // that the frames did something: the largest transform entry seen
    {
      Counting counting;
      for (int f = 0; f < kFrames; ++f) {
        if (f == 200) select(scene, 0, 1);  // the next preset
        if (f == 260) select(scene, 1, 0);  // the next character
        if (f == 330) reset(scene);         // back to rest
        const std::span<const float> T =
            step(scene, skeletons[static_cast<std::size_t>(f)], f / 30.0);
        const CharacterScene& c = current_character(scene);
        deform::blend_vertices(
            c.cache.skin(), T,
            std::span<float>(X.data(), static_cast<std::size_t>(c.cache.vertex_count()) * 3));
        for (std::size_t i = 0; i < T.size(); ++i)
          moved = std::max(moved, static_cast<double>(std::abs(T[i] - identity_entry(i))));
      }
      allocations = counting.allocations();
    }
    EXPECT_EQ(allocations, 0) << "heap allocations in " << kFrames << " frames";
    EXPECT_GT(moved, 0.01) << "the frames moved the characters";
  }
  fs::remove_all(cow.character.cache.parent_path());
}

}  // namespace
}  // namespace mimic::scene
