#include "io/vtu_writer.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/id_order.hpp"

namespace mixsph {

static_assert(std::endian::native == std::endian::little, "the VTU writer assumes a little-endian machine");

namespace {

constexpr std::uint8_t kVtkVertex = 1;

template <class T>
constexpr const char* vtkTypeName() {
  if constexpr (std::is_same_v<T, float>)
    return "Float32";
  else if constexpr (std::is_same_v<T, double>)
    return "Float64";
  else if constexpr (std::is_same_v<T, std::uint32_t>)
    return "UInt32";
  else if constexpr (std::is_same_v<T, std::int32_t>)
    return "Int32";
  else {
    static_assert(std::is_same_v<T, std::uint8_t>, "a VTK type name is missing");
    return "UInt8";
  }
}

// The appended block of a VTK XML file: each array's values, preceded by their byte count
// as UInt64, and the DataArray element that points at them by offset. Building the block
// and the elements together keeps every offset right by construction.
class AppendedData {
 public:
  AppendedData(const ExecutionPolicy& policy, std::size_t expectedBytes) : policy_(policy) {
    bytes_.reserve(expectedBytes);
  }

  // Appends `tuples` tuples of `components` values, value(tuple, component) converted to T,
  // and returns the DataArray element; an empty name leaves the Name attribute out (Points).
  template <class T, class Value>
  std::string add(std::string_view name, Index components, Index tuples, Value value) {
    std::ostringstream element;
    element << "<DataArray type=\"" << vtkTypeName<T>() << "\"";
    if (!name.empty()) element << " Name=\"" << escapeXml(name) << "\"";
    if (components != 1) element << " NumberOfComponents=\"" << components << "\"";
    // Field data has no piece to take its length from: without it VTK reads an empty array.
    element << " NumberOfTuples=\"" << tuples << "\"";
    element << " format=\"appended\" offset=\"" << bytes_.size() << "\"/>";

    const std::uint64_t count = std::uint64_t(tuples) * components * sizeof(T);
    const std::size_t start = bytes_.size();
    bytes_.resize(start + sizeof count + count);
    std::memcpy(bytes_.data() + start, &count, sizeof count);
    char* dst = bytes_.data() + start + sizeof count;
    forEachParticle(policy_, tuples, [&](Index t) {
      for (Index c = 0; c < components; ++c) {
        const T v = T(value(t, c));
        std::memcpy(dst + (std::size_t(t) * components + c) * sizeof(T), &v, sizeof(T));
      }
    });
    return element.str();
  }

  const std::string& bytes() const { return bytes_; }

 private:
  const ExecutionPolicy& policy_;
  std::string bytes_;
};

}  // namespace

std::string escapeXml(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string encodeVtu(const MixtureSolver& solver) {
  const FieldStore& s = solver.store();
  const FluidFields& f = solver.fields();
  const PhaseTable& phases = solver.phases();
  const Index K = phases.count();
  const Index n = s.size();
  const std::vector<Index> order = particlesInIdOrder(solver);
  const auto x = s.get(f.x);
  const Real* xc[3] = {x.x, x.y, x.z};
  const auto u = s.get(f.u);
  const auto rho = s.get(f.rho);
  const auto p = s.get(f.p);
  const auto alpha = s.get(f.alpha);
  const auto uk = s.get(f.uk);
  const auto id = s.get(f.id);

  // Per particle: point, velocity, density, pressure, id, K fractions and velocities, a cell.
  const std::size_t perParticle = 4 * (3 + 3 + 1 + 1 + 1 + 4 * std::size_t(K)) + 4 + 4 + 1;
  AppendedData data(solver.policy(), perParticle * n + 8 * (10 + 2 * std::size_t(K)) + 8);

  const std::string time = data.add<double>("TimeValue", 1, 1, [&](Index, Index) { return solver.time(); });
  std::vector<std::string> pointData;
  pointData.push_back(data.add<float>("velocity", 3, n, [&](Index r, Index c) { return u[order[r]][int(c)]; }));
  pointData.push_back(data.add<float>("density", 1, n, [&](Index r, Index) { return rho[order[r]]; }));
  pointData.push_back(data.add<float>("pressure", 1, n, [&](Index r, Index) { return p[order[r]]; }));
  pointData.push_back(data.add<std::uint32_t>("id", 1, n, [&](Index r, Index) { return id[order[r]]; }));
  for (Index k = 0; k < K; ++k) {
    // A scene always names its phases; a solver built by hand may not.
    const std::string name = phases[k].name.empty() ? std::to_string(k) : phases[k].name;
    pointData.push_back(
        data.add<float>("alpha_" + name, 1, n, [&](Index r, Index) { return alpha[std::size_t(order[r]) * K + k]; }));
    pointData.push_back(data.add<float>("velocity_" + name, 3, n,
                                        [&](Index r, Index c) { return uk[std::size_t(order[r]) * K + k][int(c)]; }));
  }
  const std::string points = data.add<float>("", 3, n, [&](Index r, Index c) { return xc[c][order[r]]; });
  const std::string connectivity = data.add<std::int32_t>("connectivity", 1, n, [](Index r, Index) { return r; });
  const std::string offsets = data.add<std::int32_t>("offsets", 1, n, [](Index r, Index) { return r + 1; });
  const std::string types = data.add<std::uint8_t>("types", 1, n, [](Index, Index) { return kVtkVertex; });

  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<!-- mixsph frame: step " << solver.stepCount() << " -->\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n    <FieldData>\n      " << time << "\n    </FieldData>\n"
      << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
      << "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n";
  for (const std::string& e : pointData) xml << "        " << e << "\n";
  xml << "      </PointData>\n      <Points>\n        " << points << "\n      </Points>\n"
      << "      <Cells>\n        " << connectivity << "\n        " << offsets << "\n        " << types
      << "\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  std::string out = xml.str();
  out.reserve(out.size() + data.bytes().size() + 32);
  out += data.bytes();
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

void writeVtu(const MixtureSolver& solver, const std::string& path) {
  writeFileAtomically(path, encodeVtu(solver));
}

}  // namespace mixsph
