#include "geometry/obj_file.hpp"

#include <tiny_obj_loader.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include "core/error.hpp"

namespace mixsph {

MeshData readObjFile(const std::string& path, EmptyMesh empty) {
  // tinyobjloader says little about a file it cannot open; these say what is wrong.
  if (!std::filesystem::exists(path)) throw InputError(path, "the mesh file does not exist");
  if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory, not a mesh file");
  if (!std::ifstream(path)) throw InputError(path, "the mesh file cannot be read");

  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) throw InputError(path, "not a readable OBJ file: " + reader.Error());

  const std::vector<tinyobj::real_t>& v = reader.GetAttrib().vertices;
  MeshData mesh;
  std::map<std::tuple<double, double, double>, Index> merged;
  std::vector<Index> newIndex(v.size() / 3);
  for (std::size_t i = 0; i < newIndex.size(); ++i) {
    const Vec3d p(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    if (!isFinite(p)) throw InputError(path, "vertex " + std::to_string(i + 1) + " is not finite");
    const auto [it, added] = merged.try_emplace({p.x, p.y, p.z}, Index(mesh.vertices.size()));
    if (added) mesh.vertices.push_back(p);
    newIndex[i] = it->second;
  }
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& indices = shape.mesh.indices;
    const auto& faceSizes = shape.mesh.num_face_vertices;
    std::size_t next = 0;
    for (std::size_t f = 0; f < faceSizes.size(); ++f) {
      const std::size_t corners = faceSizes[f];
      if (corners != 3) {  // a polygon tinyobjloader could not split (or a point or line element)
        next += corners;
        continue;
      }
      std::array<Index, 3> t;
      for (int k = 0; k < 3; ++k) {
        const int index = indices[next + k].vertex_index;
        if (index < 0 || std::size_t(index) >= newIndex.size())
          throw InputError(path, "face " + std::to_string(f + 1) + " refers to a vertex that does not exist");
        t[k] = newIndex[index];
      }
      next += 3;
      mesh.triangles.push_back(t);
    }
  }
  if (mesh.triangles.empty() && empty == EmptyMesh::Refuse) throw InputError(path, "holds no triangle (is it an OBJ file?)");
  return mesh;
}

}  // namespace mixsph
