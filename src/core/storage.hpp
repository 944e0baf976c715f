#pragma once
// Growing the large per-step buffers (neighbour lists, kept fluxes) without raising the peak
// memory: std::vector's resize copies the old contents into a new block while both are held,
// and doubles the capacity. Buffers that are rewritten anyway need neither.

#include <cstddef>
#include <vector>

namespace mixsph {

// Makes v hold at least `entries` elements, with entries / spareDivisor to spare when it has
// to grow, so that slowly growing demands (lists lengthening as a fluid settles) do not
// reallocate every step. The old contents are dropped when it grows.
template <class T>
void growDiscarding(std::vector<T>& v, std::size_t entries, std::size_t spareDivisor = 8) {
  if (v.size() >= entries) return;
  std::vector<T>().swap(v);  // the old block goes first
  v.reserve(entries + entries / spareDivisor);
  v.resize(entries + entries / spareDivisor);
}

// The same, keeping the contents: the one case that holds two blocks at once.
template <class T>
void growKeeping(std::vector<T>& v, std::size_t entries) {
  if (v.size() >= entries) return;
  std::vector<T> bigger;
  bigger.reserve(entries + entries / 8);
  bigger.assign(v.begin(), v.end());
  bigger.resize(entries + entries / 8);
  v.swap(bigger);
}

}  // namespace mixsph
