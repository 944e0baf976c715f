#include "io/ply_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/id_order.hpp"

namespace mixsph {

static_assert(std::endian::native == std::endian::little, "the PLY writer assumes a little-endian machine");

std::string encodePly(const MixtureSolver& solver) {
  const FieldStore& s = solver.store();
  const FluidFields& f = solver.fields();
  const Index K = solver.phases().count();
  const Index n = s.size();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment mixsph frame: t = " << solver.time() << " s, step "
         << solver.stepCount() << "\n";
  for (Index k = 0; k < K; ++k)
    header << "comment phase " << k << ": " << solver.phases()[k].name << ", rest density "
           << solver.phases()[k].restDensity << " kg/m^3\n";
  header << "element vertex " << n << "\n";
  for (const char* p : {"x", "y", "z", "vx", "vy", "vz", "density", "pressure"})
    header << "property float " << p << "\n";
  for (Index k = 0; k < K; ++k)
    header << "property float alpha_" << k << "\nproperty float u_" << k << "_x\nproperty float u_" << k
           << "_y\nproperty float u_" << k << "_z\n";
  // The display colour, the phases' colours blended by their fractions: what Blender, MeshLab
  // and Houdini show as vertex colours.
  header << "property uint id\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";

  const std::size_t floats = 8 + 4 * std::size_t(K);
  const std::size_t stride = floats * 4 + 4 + 3;
  Vec3d colors[kMaxPhases];
  for (Index k = 0; k < K; ++k) colors[k] = solver.phases()[k].color;
  std::string out = header.str();
  const std::size_t start = out.size();
  out.resize(start + stride * n);

  const std::vector<Index> order = particlesInIdOrder(solver);
  const auto id = s.get(f.id);
  const auto x = s.get(f.x);
  const auto u = s.get(f.u);
  const auto rho = s.get(f.rho);
  const auto p = s.get(f.p);
  const auto alpha = s.get(f.alpha);
  const auto uk = s.get(f.uk);
  forEachParticle(solver.policy(), n, [&](Index r) {
    const Index i = order[r];
    char* dst = out.data() + start + stride * r;
    float v[8 + 4 * kMaxPhases];
    v[0] = float(x[i].x);
    v[1] = float(x[i].y);
    v[2] = float(x[i].z);
    v[3] = float(u[i].x);
    v[4] = float(u[i].y);
    v[5] = float(u[i].z);
    v[6] = float(rho[i]);
    v[7] = float(p[i]);
    for (Index k = 0; k < K; ++k) {
      const Vec3 w = uk[std::size_t(i) * K + k];
      v[8 + 4 * k] = float(alpha[std::size_t(i) * K + k]);
      v[9 + 4 * k] = float(w.x);
      v[10 + 4 * k] = float(w.y);
      v[11 + 4 * k] = float(w.z);
    }
    std::memcpy(dst, v, floats * 4);
    const std::uint32_t pid = id[i];
    std::memcpy(dst + floats * 4, &pid, 4);
    Vec3d c;
    for (Index k = 0; k < K; ++k) c += colors[k] * double(alpha[std::size_t(i) * K + k]);
    for (int d = 0; d < 3; ++d)
      dst[floats * 4 + 4 + d] = char(std::uint8_t(std::lround(255 * std::clamp(c[d], 0.0, 1.0))));
  });
  return out;
}

void writePly(const MixtureSolver& solver, const std::string& path) {
  writeFileAtomically(path, encodePly(solver));
}

}  // namespace mixsph
