#pragma once
// The one description of the scene format: every key, its unit, default, range and meaning.

#include <string>

#include "scene/scene.hpp"
#include "scene/schema.hpp"

namespace mixsph {

const schema::Object<Scene>& sceneSchema();

// docs/scene-reference.md, generated from sceneSchema() (`mixsph scene-reference`).
std::string sceneReferenceMarkdown();

}  // namespace mixsph
