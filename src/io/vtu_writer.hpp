#pragma once
// Frames as VTK XML UnstructuredGrid (.vtu), the format ParaView and VisIt read natively: one
// vertex cell (VTK_VERTEX) per fluid particle, in particle-id order like the PLY frames, the
// values as binary appended raw data (header_type UInt64, little endian). Points are Float32
// x y z; the PointData are the PLY frame's attributes, named for ParaView: `velocity` (3),
// `density`, `pressure`, `id` (UInt32), and per phase, by the phase's name,
// `alpha_<name>` and `velocity_<name>` (3). FieldData `TimeValue` (Float64) holds the
// simulated time, so a single file shows its time too. A time series is a .pvd collection of
// such files (io/pvd_writer.hpp).

#include <string>
#include <string_view>

#include "mixture/mixture_solver.hpp"

namespace mixsph {

// Serialises the fluid of `solver` (bytes of a complete .vtu file).
std::string encodeVtu(const MixtureSolver& solver);

// Writes the frame atomically to `path`; throws std::runtime_error naming the path on failure.
void writeVtu(const MixtureSolver& solver, const std::string& path);

// `text` as XML attribute content: phase and file names may hold any character.
std::string escapeXml(std::string_view text);

}  // namespace mixsph
