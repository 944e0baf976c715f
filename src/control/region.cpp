#include "control/region.hpp"

namespace mixsph {

Region::Region(std::vector<std::unique_ptr<Shape>> shapes) : shapes_(std::move(shapes)) {
  for (const auto& s : shapes_) bounds_.grow(s->bounds());
}

}  // namespace mixsph
