#include "firmware/geometry/import.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <assimp/Importer.hpp>

#include "firmware/core/error.hpp"
#include "firmware/core/file_policy.hpp"
#include "firmware/core/log.hpp"
#include "firmware/geometry/import_limits.hpp"
#include "firmware/geometry/mesh_io.hpp"

namespace mimic::geometry {
namespace {

constexpr int kMaxNodeDepth = 256;

// Appends the triangles of every mesh below `node`, positions moved by the node transforms.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             std::vector<double>& V, std::vector<int>& F, const std::string& where, int depth) {
  // assimp builds node trees of any depth from a file; this walk is recursive.
  if (depth > kMaxNodeDepth)
    throw error_at(where, fmt::format("nodes nested more than {} deep", kMaxNodeDepth));
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(V.size() / 3);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      for (const ai_real c : {p.x, p.y, p.z})
        if (!std::isfinite(c) || std::abs(c) > kMaxCoordinate)
          throw error_at(where, fmt::format("vertex {} of mesh '{}' is at ({}, {}, {}): expected "
                                            "finite coordinates of magnitude at most {:g}",
                                            v, mesh.mName.C_Str(), p.x, p.y, p.z, kMaxCoordinate));
      V.insert(V.end(),
               {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw error_at(where,
                         fmt::format("face {} of mesh '{}' names vertex {} of {}", f,
                                     mesh.mName.C_Str(), face.mIndices[k], mesh.mNumVertices));
        F.push_back(base + static_cast<int>(face.mIndices[k]));
      }
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], transform, V, F, where, depth + 1);
}

// Every face of every mesh names 1 or more vertices, each in range, and each mesh's primitive
// types are those of its faces (what triangulation relies on). The loaders leave the scene
// writable until post-processing, which changes it in place too.
void check_faces(const aiScene& scene, const std::string& where) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    aiMesh& mesh = *scene.mMeshes[m];
    unsigned types = 0;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 0 || !face.mIndices)
        throw error_at(where,
                       fmt::format("face {} of mesh '{}' names no vertex", f, mesh.mName.C_Str()));
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          throw error_at(where,
                         fmt::format("face {} of mesh '{}' names vertex {} of {}", f,
                                     mesh.mName.C_Str(), face.mIndices[k], mesh.mNumVertices));
      types |= face.mNumIndices == 1   ? aiPrimitiveType_POINT
               : face.mNumIndices == 2 ? aiPrimitiveType_LINE
               : face.mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                       : aiPrimitiveType_POLYGON;
    }
    mesh.mPrimitiveTypes = types;
  }
}

}  // namespace

ImportResult import_mesh(const std::filesystem::path& path, const MeshCheckOptions& options) {
  const std::string where = path.string();
  // A regular file of bounded size before anything opens it (assimp would read a FIFO forever),
  // whose declared counts fit in it (assimp reserves what a header declares).
  check_input_file(path, input_limit::mesh);
  check_declared_counts(path);
  ImportResult result;
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext == ".off") {
    // Our own indexed reader (file:line diagnostics): assimp's OFF loader un-indexes every face,
    // which then costs a weld of 3 #F vertices (most of a 100k-vertex bake's import).
    result.mesh = read_off(path);
    if (result.mesh.face_count() == 0) throw error_at(where, "the file holds no triangles");
  } else {
    Assimp::Importer importer;
    // Keep assimp from dropping anything itself: we weld, clean and check ourselves so that every
    // refusal names the problem.
    const aiScene* scene = importer.ReadFile(where, 0);
    if (!scene || !scene->mRootNode)
      throw error_at(where, fmt::format("cannot read the mesh: {}", importer.GetErrorString()));
    // assimp's post-processing asserts (abort()s the process) on a scene its own loader made from
    // a damaged file, e.g. a PLY face with no vertices: its faces are checked first.
    check_faces(*scene, where);
    scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode)
      throw error_at(where, fmt::format("cannot read the mesh: {}", importer.GetErrorString()));
    std::vector<double> V;
    std::vector<int> F;
    collect(*scene, *scene->mRootNode, aiMatrix4x4(), V, F, where, 0);
    if (F.empty()) throw error_at(where, "the file holds no triangles");
    result.mesh.V =
        Eigen::Map<const Vertices>(V.data(), static_cast<Eigen::Index>(V.size() / 3), 3);
    result.mesh.F = Eigen::Map<const Faces>(F.data(), static_cast<Eigen::Index>(F.size() / 3), 3);
  }
  result.clean = clean_mesh(result.mesh);
  if (result.clean.welded || result.clean.degenerate_faces || result.clean.unreferenced)
    log::debug("{}: welded {} vertices, dropped {} collapsed faces and {} unused vertices", where,
               result.clean.welded, result.clean.degenerate_faces, result.clean.unreferenced);
  check_mesh(result.mesh, where, options);
  return result;
}

}  // namespace mimic::geometry
