#pragma once
// Scene files: read, override, validate, resolve. Every problem is an InputError that names
// the file and the JSON path of the offending value; nothing is simulated or written before
// the whole scene has been checked.

#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

// Applies "path=value" to a scene document. The path is dotted, with array indices as
// [i] or .i ("phases[0].density", "model.drag.coefficient"); the value is JSON if it parses
// as JSON, a string otherwise. Missing objects along the path are created; the index one
// past the end of an array appends to it.
void applyOverride(schema::Json& doc, const std::string& assignment);

// Validates a document and resolves what depends on several values (the time step, the
// domain in the solver parameters). `where` names the source in messages.
Scene readScene(const schema::Json& doc, const std::string& where);

// Reads a scene file, applies the overrides in order, then readScene().
Scene loadScene(const std::string& file, const std::vector<std::string>& overrides = {});
// The same for a scene's JSON text held in memory (the Python module's dicts): `where` names it
// in messages, and mesh and image files named by relative path are looked for in the folder `base`.
Scene parseScene(const std::string& text, const std::string& where, const std::string& base,
                 const std::vector<std::string>& overrides = {});

// The resolved scene as JSON: every parameter, defaults included; a valid scene file itself.
schema::Json resolvedScene(const Scene& scene);
// The values derived from several parameters (time step, support radius, stiffness, steps).
schema::Json derivedValues(const Scene& scene);

// Steps per output frame: round(1 / (frame_rate dt)), at least 1.
std::uint64_t stepsPerFrame(const Scene& scene);
// Steps to reach the end time: ceil(end / dt) (rounded to the nearest when within 1e-9).
std::uint64_t totalSteps(const Scene& scene);

}  // namespace mixsph
