#include "particles/field_store.hpp"

#include <algorithm>

namespace mixsph {

void FieldStore::resize(Index n) {
  size_ = n;
  for (auto& f : fields_) f->resize(n);
}

void FieldStore::permute(const ExecutionPolicy& policy, std::span<const Index> order) {
  const Index n = Index(order.size());
  std::size_t largest = 0;
  for (const auto& f : fields_)
    if (f->role == FieldRole::State) largest = std::max(largest, f->elementBytes());
  if (scratch_.size() < largest * n) scratch_.resize(largest * n);
  for (auto& f : fields_) {
    if (f->role == FieldRole::State) {
      f->gatherInto(policy, order, scratch_.data());
      f->assignFrom(policy, scratch_.data(), n);
    } else {
      f->resize(n);
    }
  }
  size_ = n;
}

std::size_t FieldStore::bytesPerParticle() const {
  std::size_t b = 0;
  for (const auto& f : fields_) b += f->elementBytes();
  return b;
}

std::size_t FieldStore::allocatedBytes() const {
  std::size_t b = scratch_.capacity();
  for (const auto& f : fields_) b += f->capacityBytes();
  return b;
}

}  // namespace mixsph
