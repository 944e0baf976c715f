#pragma once
// Reading triangle meshes from Wavefront OBJ files (with tinyobjloader). Polygons are split into
// triangles; vertices at the same position are merged, so meshes exported with a vertex per
// corner still share their edges.

#include <string>

#include "geometry/mesh_data.hpp"

namespace mixsph {

enum class EmptyMesh { Refuse, Allow };

// Throws InputError naming `path` if the file is missing, unreadable, not an OBJ, or holds no
// triangle (unless `empty` is Allow: the surface of a phase absent from a frame).
MeshData readObjFile(const std::string& path, EmptyMesh empty = EmptyMesh::Refuse);

}  // namespace mixsph
