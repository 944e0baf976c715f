#include "particles/field_store.hpp"

#include <algorithm>
#include <functional>

namespace mixsph {

void FieldStore::resize(Index n) {
  size_ = n;
  for (auto& f : fields_) f->resize(n);
}

void FieldStore::permute(const ExecutionPolicy& policy, std::span<const Index> order) {
  const Index n = Index(order.size());
  std::size_t component = 0;
  for (const auto& f : fields_)
    if (f->role == FieldRole::State) component = std::max(component, f->componentBytes());
  // Staging: the largest scratch field (its contents are dead until the next step writes it),
  // other than one that holds the order itself (the solver's sort writes it into rho's storage).
  const auto* orderBytes = reinterpret_cast<const std::byte*>(order.data());
  auto holdsOrder = [&](FieldBase& f) {
    const std::less<const std::byte*> below;
    return !below(orderBytes, f.storage()) && below(orderBytes, f.storage() + f.sizeBytes());
  };
  std::byte* staging = nullptr;
  std::size_t best = 0;
  for (auto& f : fields_)
    if (f->role == FieldRole::Scratch && f->elementBytes() * size_ >= component * n && f->elementBytes() > best &&
        !holdsOrder(*f)) {
      best = f->elementBytes();
      staging = f->storage();
    }
  if (!staging) {
    if (scratch_.size() < component * n) scratch_.resize(component * n);
    staging = scratch_.data();
  }
  for (auto& f : fields_)
    if (f->role == FieldRole::State) f->permuteInPlace(policy, order, staging);
  for (auto& f : fields_)
    if (f->role == FieldRole::Scratch) f->resize(n);
  size_ = n;
}

void FieldStore::save(ByteWriter& out) const {
  out.put<std::uint64_t>(size_);
  out.put<std::uint64_t>(fields_.size());
  for (const auto& f : fields_) {
    out.putString(f->name());
    out.put<std::uint64_t>(f->elementBytes());
    out.put<std::uint64_t>(f->sizeBytes());
    out.putBytes(const_cast<FieldBase&>(*f).storage(), f->sizeBytes());
  }
}

void FieldStore::load(ByteReader& in) {
  const auto n = in.get<std::uint64_t>();
  if (in.get<std::uint64_t>() != fields_.size()) throw StreamError("the particle fields differ in number");
  if (n > in.remaining()) throw StreamError("the particle count runs past the end");
  resize(Index(n));
  for (auto& f : fields_) {
    const std::string name = in.getString();
    if (name != f->name()) throw StreamError("particle field '" + f->name() + "' is missing (found '" + name + "')");
    if (in.get<std::uint64_t>() != f->elementBytes() || in.get<std::uint64_t>() != f->sizeBytes())
      throw StreamError("particle field '" + name + "' differs in size");
    in.getBytes(f->storage(), f->sizeBytes());
  }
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
