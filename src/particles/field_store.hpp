#pragma once
// The per-particle arrays of a particle set, in one store. Each field is a contiguous array
// of `components` values per particle (structure of arrays at the field level; the values of
// one particle's phases sit together). The spatial sort permutes every state field at once,
// so a solver that adds a field never has to remember to reorder it.

#include <cstddef>
#include <cstring>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/byte_stream.hpp"
#include "core/parallel.hpp"
#include "core/vec3.hpp"
#include "core/vec3_array.hpp"

namespace mixsph {

// State fields carry the simulation from step to step and are permuted by the sort. Scratch
// fields are recomputed every step before they are read; the sort only resizes them (and the
// solver's sort keeps its keys and its order in two of them meanwhile, scratchAs).
enum class FieldRole { State, Scratch };

template <class T>
struct FieldId {
  std::uint32_t slot = ~0u;
  bool valid() const { return slot != ~0u; }
};

// A 3-vector field stored as three Real columns (see vec3_array.hpp).
struct Vec3FieldId {
  FieldId<Real> x, y, z;
};

class FieldStore {
 public:
  // Adds a field of `components` values of T per particle; names are unique.
  template <class T>
  FieldId<T> add(std::string name, Index components = 1, FieldRole role = FieldRole::State) {
    static_assert(std::is_trivially_copyable_v<T>);
    auto field = std::make_unique<Field<T>>(std::move(name), components, role);
    field->resize(size_);
    fields_.push_back(std::move(field));
    return FieldId<T>{std::uint32_t(fields_.size() - 1)};
  }

  // Adds a 3-vector field as the columns name.x, name.y, name.z.
  Vec3FieldId addColumns(const std::string& name, FieldRole role = FieldRole::State) {
    return {add<Real>(name + ".x", 1, role), add<Real>(name + ".y", 1, role), add<Real>(name + ".z", 1, role)};
  }
  Vec3ArrayView get(Vec3FieldId id) { return {get(id.x).data(), get(id.y).data(), get(id.z).data(), size_}; }
  ConstVec3ArrayView get(Vec3FieldId id) const { return {get(id.x).data(), get(id.y).data(), get(id.z).data(), size_}; }

  template <class T>
  std::span<T> get(FieldId<T> id) {
    return static_cast<Field<T>&>(*fields_.at(id.slot)).span();
  }
  template <class T>
  std::span<const T> get(FieldId<T> id) const {
    return static_cast<const Field<T>&>(*fields_.at(id.slot)).span();
  }
  // A field that is added only in some configurations: its values, or none where it was not added.
  template <class T>
  std::span<T> getIfAdded(FieldId<T> id) {
    return id.valid() ? get(id) : std::span<T>{};
  }
  template <class T>
  std::span<const T> getIfAdded(FieldId<T> id) const {
    return id.valid() ? get(id) : std::span<const T>{};
  }
  // A scratch field's storage as values of U, as many as it holds: for work done before the
  // field is next written (the sort's cell keys, in the storage of the next fractions, and its
  // order, in the density's).
  template <class U, class T>
  std::span<U> scratchAs(FieldId<T> id) {
    static_assert(std::is_trivially_copyable_v<U> && alignof(U) <= alignof(T));
    FieldBase& f = *fields_.at(id.slot);
    if (f.role != FieldRole::Scratch) throw std::logic_error("scratchAs: '" + f.name() + "' is a state field");
    return {reinterpret_cast<U*>(f.storage()), f.sizeBytes() / sizeof(U)};
  }
  // A field looked up by name, or an invalid id (for tools that read a snapshot).
  template <class T>
  FieldId<T> find(const std::string& name) const {
    for (std::uint32_t s = 0; s < fields_.size(); ++s)
      if (fields_[s]->name() == name && dynamic_cast<const Field<T>*>(fields_[s].get())) return {s};
    return {};
  }

  // Exchanges the contents of two fields of the same shape (double buffering).
  template <class T>
  void swap(FieldId<T> a, FieldId<T> b) {
    static_cast<Field<T>&>(*fields_.at(a.slot)).data.swap(static_cast<Field<T>&>(*fields_.at(b.slot)).data);
  }

  Index size() const { return size_; }
  void resize(Index n);

  // Reorders the state fields so that new particle i is old particle order[i], keeping the
  // first order.size() particles (a shorter order removes particles). Scratch fields are
  // resized and left unspecified. Fields are reordered one component at a time through a
  // staging buffer of one component per particle, which is the storage of the largest
  // scratch field when that is big enough and does not hold `order` itself: the reorder needs
  // no memory of its own.
  void permute(const ExecutionPolicy& policy, std::span<const Index> order);

  // Every field, state and scratch, by name and bytes (a checkpoint), and back into a store
  // with the same fields: load() throws StreamError naming a field that is missing or differs.
  void save(ByteWriter& out) const;
  void load(ByteReader& in);

  // Bytes held per particle, all fields together, and in total (capacity, not size).
  std::size_t bytesPerParticle() const;
  std::size_t allocatedBytes() const;

 private:
  struct FieldBase {
    FieldBase(std::string n, Index c, FieldRole r) : name_(std::move(n)), components(c), role(r) {}
    virtual ~FieldBase() = default;
    virtual void resize(Index n) = 0;
    virtual std::size_t elementBytes() const = 0;
    virtual std::size_t capacityBytes() const = 0;
    virtual std::size_t componentBytes() const = 0;
    virtual std::byte* storage() = 0;
    virtual std::size_t sizeBytes() const = 0;
    virtual void permuteInPlace(const ExecutionPolicy&, std::span<const Index> order, std::byte* staging) = 0;
    const std::string& name() const { return name_; }
    std::string name_;
    Index components;
    FieldRole role;
  };

  template <class T>
  struct Field final : FieldBase {
    using FieldBase::FieldBase;
    std::vector<T> data;
    std::span<T> span() { return data; }
    std::span<const T> span() const { return data; }
    void resize(Index n) override { data.resize(std::size_t(n) * components); }
    std::size_t elementBytes() const override { return sizeof(T) * components; }
    std::size_t capacityBytes() const override { return data.capacity() * sizeof(T); }
    std::size_t componentBytes() const override { return sizeof(T); }
    std::byte* storage() override { return reinterpret_cast<std::byte*>(data.data()); }
    std::size_t sizeBytes() const override { return data.size() * sizeof(T); }
    void permuteInPlace(const ExecutionPolicy& policy, std::span<const Index> order, std::byte* staging) override {
      // Component k of every particle is gathered, then written back; the other components
      // are untouched meanwhile, so each gather still reads the old arrangement.
      T* st = reinterpret_cast<T*>(staging);
      T* d = data.data();
      const Index c = components, n = Index(order.size());
      for (Index k = 0; k < c; ++k) {
        forEachParticle(policy, n, [&](Index i) { st[i] = d[std::size_t(order[i]) * c + k]; });
        forEachParticle(policy, n, [&](Index i) { d[std::size_t(i) * c + k] = st[i]; });
      }
      data.resize(std::size_t(n) * c);
    }
  };

  std::vector<std::unique_ptr<FieldBase>> fields_;
  std::vector<std::byte> scratch_;  // shared staging buffer for permute()
  Index size_ = 0;
};

}  // namespace mixsph
