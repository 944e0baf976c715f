#include "render/render_settings.hpp"

#include <charconv>

#include "core/error.hpp"

namespace mixsph {

void parseImageSize(const std::string& text, RenderSettings& settings, const std::string& option) {
  const std::size_t x = text.find_first_of("xX");
  int w = 0, h = 0;
  auto parse = [](std::string_view s, int& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  const std::string_view all(text);
  if (x == std::string::npos || !parse(all.substr(0, x), w) || !parse(all.substr(x + 1), h))
    throw InputError(option, "expected WIDTHxHEIGHT in pixels (e.g. 960x540), got '" + text + "'");
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide)
    throw InputError(option,
                     "width and height must lie in [1, " + std::to_string(kMaxImageSide) + "], got '" + text + "'");
  settings.width = w;
  settings.height = h;
}

}  // namespace mixsph
