// The Python module `mixsph` (pybind11): a scene from a file or a dict with --set-style
// overrides, stepped from Python; the particle fields as NumPy arrays that view the solver's
// own storage (no copy); frames written as the program writes them. docs/library.md.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/build_info.hpp"
#include "core/error.hpp"
#include "io/ply_writer.hpp"
#include "io/simulation.hpp"
#include "io/vtu_writer.hpp"
#include "mixture/diagnostics.hpp"
#include "scene/scene_loader.hpp"

namespace py = pybind11;

namespace mixsph {
namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(Real), "phase velocities are viewed as (n, K, 3) arrays of Real");

// A read-only array over `data` (shape; strides in elements of T) that keeps `owner`, the
// Python Simulation, alive while it lives. It views the solver's columns as they are: a step
// sorts the particles again (and an emitter may move the columns), so it is read before the
// next step, or copied.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle owner) {
  for (py::ssize_t& s : strides) s *= py::ssize_t(sizeof(T));
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

// os.fspath(value) as a string: a str or any os.PathLike; `what` names the argument.
std::string pathString(const py::object& value, const char* what) {
  py::object path;
  try {
    path = py::module_::import("os").attr("fspath")(value);
  } catch (py::error_already_set&) {
    path = py::none();
  }
  if (!py::isinstance<py::str>(path)) throw py::type_error(std::string(what) + ": a path (str or os.PathLike)");
  return path.cast<std::string>();
}

class PySimulation;
MixtureSolver& solverOf(const py::object& self);

// A per-particle column of one value (density, pressure, id) as an (n,) view.
template <class T>
py::array columnView(const py::object& self, FieldId<T> FluidFields::*field) {
  const MixtureSolver& solver = solverOf(self);
  const auto column = solver.store().get(solver.fields().*field);
  return view(column.data(), {py::ssize_t(column.size())}, {1}, self);
}

class PySimulation {
 public:
  PySimulation(const py::object& scene, const std::vector<std::string>& overrides, int threads,
               const py::object& baseDir) {
    Scene loaded;
    std::string source;
    if (py::isinstance<py::dict>(scene)) {
      // Through JSON text, so that a dict meets the file's checks (depth, numbers) and messages.
      source = "<dict>";
      const std::string text = py::str(py::module_::import("json").attr("dumps")(scene));
      const std::string base =
          baseDir.is_none() ? std::filesystem::current_path().string() : pathString(baseDir, "base_dir");
      loaded = parseScene(text, source, base, overrides);
    } else {
      if (!py::hasattr(scene, "__fspath__") && !py::isinstance<py::str>(scene))
        throw py::type_error("scene: a path (str or os.PathLike) or a dict");
      source = pathString(scene, "scene");
      loaded = loadScene(source, overrides);
    }
    sim_ = std::make_unique<Simulation>(std::move(loaded), source, ExecutionPolicy{threads});
  }

  MixtureSolver& solver() { return sim_->solver(); }
  const Scene& scene() const { return sim_->scene(); }

  // Advances by `n` steps, without the GIL (other Python threads run meanwhile).
  void step(std::uint64_t n) {
    py::gil_scoped_release release;
    for (std::uint64_t s = 0; s < n; ++s) sim_->solver().step();
  }
  // Steps until the time reaches `t` (s); returns the steps taken.
  std::uint64_t advanceTo(double t) {
    py::gil_scoped_release release;
    MixtureSolver& s = sim_->solver();
    const double dt = s.params().timeStep;
    std::uint64_t taken = 0;
    // As the run loop counts: the step whose end is within half a step of t is the last.
    while (s.time() + 0.5 * dt < t) {
      s.step();
      ++taken;
    }
    return taken;
  }

 private:
  std::unique_ptr<Simulation> sim_;
};

MixtureSolver& solverOf(const py::object& self) {
  return self.cast<PySimulation&>().solver();
}

py::dict diagnostics(const MixtureSolver& solver) {
  const MixtureDiagnostics d = diagnose(solver);
  py::list volume, centroid, minAlpha;
  for (std::size_t k = 0; k < d.volume.size(); ++k) {
    volume.append(d.volume[k]);
    centroid.append(py::make_tuple(d.centroid[k].x, d.centroid[k].y, d.centroid[k].z));
    minAlpha.append(d.minAlpha[k]);
  }
  py::dict out;
  out["particles"] = d.fluidCount;
  out["max_speed"] = d.maxSpeed;
  out["mean_density_error"] = d.meanDensityError;
  out["max_density_error"] = d.maxDensityError;
  out["volume"] = volume;
  out["centroid"] = centroid;
  out["min_alpha"] = minAlpha;
  out["momentum"] = py::make_tuple(d.momentum.x, d.momentum.y, d.momentum.z);
  out["mass"] = d.mass;
  out["kinetic_energy"] = d.kineticEnergy;
  out["potential_energy"] = d.potentialEnergy;
  return out;
}

}  // namespace
}  // namespace mixsph

PYBIND11_MODULE(mixsph, m) {
  using namespace mixsph;
  m.doc() = "mixsph: the dynamic non-equilibrium mixture model (Jiang & Lan 2021) in SPH";
  m.attr("__version__") = build::version();
  m.attr("commit") = build::commit();
  m.attr("precision") = build::precision();  // of the particle fields: "float" or "double"
  // A scene that cannot be simulated (the message names the file or "<dict>" and the JSON path).
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  // The state stopped being finite, or a speed passed the CFL limit.
  py::register_exception<BlowUpError>(m, "BlowUpError", PyExc_RuntimeError);
  // A frame that could not be written.
  py::register_exception<WriteError>(m, "WriteError", PyExc_OSError);

  py::class_<PySimulation>(m, "Simulation", R"(A scene, sampled and settled as `mixsph run` does, ready to step.

scene: a scene file (str or os.PathLike) or a dict of the same JSON; overrides: "path=value"
strings applied in order, as --set; threads: OpenMP threads (0: OpenMP's default); base_dir:
where a dict's relative mesh and image paths are looked up (default: the working directory).

The arrays (positions, alpha, ...) view the solver's storage, read-only and in its sorted
order (ids gives each particle's stable number). A step sorts again and an emitter may move the
storage: read them before the next step, or copy them (numpy.array(a)).)")
      .def(py::init<const py::object&, const std::vector<std::string>&, int, const py::object&>(), py::arg("scene"),
           py::arg("overrides") = std::vector<std::string>{}, py::arg("threads") = 0, py::arg("base_dir") = py::none())
      .def("step", &PySimulation::step, py::arg("n") = 1, "Advances by n time steps.")
      .def("advance_to", &PySimulation::advanceTo, py::arg("time"),
           "Steps until the simulated time reaches `time` (s); returns the number of steps taken.")
      .def_property_readonly(
          "time", [](PySimulation& s) { return s.solver().time(); }, "Simulated time (s).")
      .def_property_readonly(
          "steps", [](PySimulation& s) { return s.solver().stepCount(); }, "Steps taken.")
      .def_property_readonly(
          "dt", [](PySimulation& s) { return s.solver().params().timeStep; }, "Time step (s).")
      .def_property_readonly(
          "end_time", [](PySimulation& s) { return s.scene().time.end; }, "The scene's time.end (s).")
      .def_property_readonly(
          "spacing", [](PySimulation& s) { return s.solver().params().spacing; },
          "Particle spacing s (m); each particle's rest volume is s^3.")
      .def_property_readonly("particle_count", [](PySimulation& s) { return s.solver().particleCount(); })
      .def_property_readonly("phase_names",
                             [](PySimulation& s) {
                               std::vector<std::string> names;
                               for (const Phase& p : s.solver().phases().phases()) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly(
          "phase_densities",
          [](PySimulation& s) {
            std::vector<double> rho;
            for (const Phase& p : s.solver().phases().phases()) rho.push_back(p.restDensity);
            return rho;
          },
          "Rest densities rho_k (kg/m^3).")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            MixtureSolver& solver = solverOf(self);
            const auto x = solver.store().get(solver.fields().x);
            const py::ssize_t n = x.size();
            return py::make_tuple(view(x.x, {n}, {1}, self), view(x.y, {n}, {1}, self), view(x.z, {n}, {1}, self));
          },
          "(x, y, z): three arrays of n positions (m), the columns the solver keeps.")
      .def_property_readonly(
          "velocity",
          [](py::object self) {
            MixtureSolver& solver = solverOf(self);
            const auto u = solver.store().get(solver.fields().u);
            return view(reinterpret_cast<const Real*>(u.data()), {py::ssize_t(u.size()), 3}, {3, 1}, self);
          },
          "(n, 3): the mixture velocity u = sum_k alpha_k u_k (m/s).")
      .def_property_readonly(
          "alpha",
          [](py::object self) {
            MixtureSolver& solver = solverOf(self);
            const auto a = solver.store().get(solver.fields().alpha);
            const py::ssize_t K = solver.phases().count();
            return view(a.data(), {py::ssize_t(solver.particleCount()), K}, {K, 1}, self);
          },
          "(n, K): the volume fractions alpha_k.")
      .def_property_readonly(
          "phase_velocities",
          [](py::object self) {
            MixtureSolver& solver = solverOf(self);
            const auto uk = solver.store().get(solver.fields().uk);
            const py::ssize_t K = solver.phases().count();
            return view(reinterpret_cast<const Real*>(uk.data()), {py::ssize_t(solver.particleCount()), K, 3},
                        {3 * K, 3, 1}, self);
          },
          "(n, K, 3): the phase velocities u_k (m/s).")
      .def_property_readonly(
          "density", [](const py::object& self) { return columnView(self, &FluidFields::rho); },
          "(n,): the density estimate rho_i of the last step (kg/m^3).")
      .def_property_readonly(
          "pressure", [](const py::object& self) { return columnView(self, &FluidFields::p); },
          "(n,): the pressure of the last step (Pa).")
      .def_property_readonly(
          "ids", [](const py::object& self) { return columnView(self, &FluidFields::id); },
          "(n,): each particle's stable id (0..N0-1 at the start, then in order of emission).")
      .def(
          "diagnostics", [](PySimulation& s) { return diagnostics(s.solver()); },
          "What stats.csv reports of the state now: volumes, centroids, density error, energy, ...")
      .def(
          "write_ply", [](PySimulation& s, const py::object& path) { writePly(s.solver(), pathString(path, "path")); },
          py::arg("path"), "Writes the state as the program's PLY frames (binary, in id order, with colours).")
      .def(
          "write_vtu", [](PySimulation& s, const py::object& path) { writeVtu(s.solver(), pathString(path, "path")); },
          py::arg("path"), "Writes the state as the program's VTU frames (ParaView).");
}
