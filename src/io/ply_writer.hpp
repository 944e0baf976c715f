#pragma once
// Frames as binary little-endian PLY: one vertex per fluid particle, in particle-id order,
// with float properties x y z vx vy vz density pressure, then per phase k
// alpha_k u_k_x u_k_y u_k_z, then the uint id, then uchar red green blue: the phases'
// display colours blended by the fractions, which Blender, MeshLab and Houdini show as vertex
// colours. ParaView, Houdini and Blender read it; so does a few lines of Python
// (tests/read_ply.py).

#include <string>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

// Serialises the fluid of `solver` (bytes of a complete PLY file).
std::string encodePly(const MixtureSolver& solver);

// Writes the frame atomically to `path`.
void writePly(const MixtureSolver& solver, const std::string& path);

}  // namespace mixsph
