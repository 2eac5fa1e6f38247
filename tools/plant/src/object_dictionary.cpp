// The emulated drives' object dictionary: a sorted, fixed vector of entries and a hash of
// their keys.
#include "mimetic/plant/object_dictionary.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "mimetic/hal/canopen/sdo.hpp"

namespace mimetic::plant {

using hal::canopen::SdoAbort;

namespace {

constexpr std::uint32_t mask(std::uint8_t size) noexcept {
  return size >= 4 ? 0xFFFFFFFFu : (1u << (8u * size)) - 1u;
}

constexpr std::uint32_t code(SdoAbort a) noexcept {
  return static_cast<std::uint32_t>(a);
}

bool before(const OdEntry& e, std::uint32_t key) noexcept {
  return odKey(e.index, e.subIndex) < key;
}

}  // namespace

void ObjectDictionary::add(std::uint16_t index, std::uint8_t subIndex, std::uint8_t size,
                           OdAccess access, std::uint32_t factory, OdMappable mappable) {
  char where[32];
  std::snprintf(where, sizeof where, "0x%04X:%02X", index, subIndex);
  if (sealed_) throw std::logic_error(std::string("object dictionary sealed: cannot add ") + where);
  if (size != 1 && size != 2 && size != 4) {
    throw std::invalid_argument(std::string("object ") + where + ": size must be 1, 2 or 4");
  }
  for (const OdEntry& e : entries_) {
    if (e.index == index && e.subIndex == subIndex) {
      throw std::invalid_argument(std::string("object ") + where + " defined twice");
    }
  }
  const std::uint32_t v = factory & mask(size);
  entries_.push_back({index, subIndex, size, access, mappable, v, v});
}

void ObjectDictionary::seal() {
  std::sort(entries_.begin(), entries_.end(), [](const OdEntry& a, const OdEntry& b) {
    return odKey(a.index, a.subIndex) < odKey(b.index, b.subIndex);
  });
  entries_.shrink_to_fit();
  if (entries_.size() >= kEmptySlot) throw std::invalid_argument("object dictionary too large");
  std::size_t slots = 16;
  slotShift_ = 28;
  while (slots < 4 * entries_.size()) {
    slots *= 2;
    --slotShift_;
  }
  slots_.assign(slots, Slot{});
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const std::uint32_t key = odKey(entries_[i].index, entries_[i].subIndex);
    std::size_t s = home(key);
    while (slots_[s].entry != kEmptySlot) s = (s + 1) & (slots - 1);
    slots_[s] = {key, static_cast<std::uint16_t>(i)};
  }
  sealed_ = true;
}

std::size_t ObjectDictionary::home(std::uint32_t key) const noexcept {
  return static_cast<std::uint32_t>(key * 0x9E3779B1u) >> slotShift_;  // Fibonacci hashing
}

const OdEntry* ObjectDictionary::find(std::uint16_t index, std::uint8_t subIndex) const noexcept {
  if (slots_.empty()) return nullptr;  // not sealed yet
  const std::uint32_t key = odKey(index, subIndex);
  const std::size_t last = slots_.size() - 1;
  for (std::size_t s = home(key);; s = (s + 1) & last) {
    const Slot& slot = slots_[s];
    if (slot.entry == kEmptySlot) return nullptr;
    if (slot.key == key) return &entries_[slot.entry];
  }
}

OdEntry* ObjectDictionary::findMutable(std::uint16_t index, std::uint8_t subIndex) noexcept {
  return const_cast<OdEntry*>(std::as_const(*this).find(index, subIndex));
}

bool ObjectDictionary::hasIndex(std::uint16_t index) const noexcept {
  const auto it = std::lower_bound(entries_.begin(), entries_.end(), odKey(index, 0), before);
  return it != entries_.end() && it->index == index;
}

std::uint32_t ObjectDictionary::get(std::uint16_t index, std::uint8_t subIndex) const noexcept {
  const OdEntry* e = find(index, subIndex);
  return e != nullptr ? e->value : 0;
}

bool ObjectDictionary::set(std::uint16_t index, std::uint8_t subIndex,
                           std::uint32_t value) noexcept {
  OdEntry* e = findMutable(index, subIndex);
  if (e == nullptr) return false;
  e->value = value & mask(e->size);
  return true;
}

std::uint32_t ObjectDictionary::checkRead(std::uint16_t index,
                                          std::uint8_t subIndex) const noexcept {
  if (find(index, subIndex) != nullptr) return 0;
  return hasIndex(index) ? code(SdoAbort::NoSubIndex) : code(SdoAbort::NoObject);
}

std::uint32_t ObjectDictionary::checkWrite(std::uint16_t index, std::uint8_t subIndex,
                                           std::uint8_t size) const noexcept {
  const OdEntry* e = find(index, subIndex);
  if (e == nullptr) return hasIndex(index) ? code(SdoAbort::NoSubIndex) : code(SdoAbort::NoObject);
  if (e->access != OdAccess::ReadWrite) return code(SdoAbort::ReadOnly);
  if (size != 0 && size != e->size) return code(SdoAbort::LengthMismatch);
  return 0;
}

void ObjectDictionary::reset(std::uint16_t firstIndex, std::uint16_t lastIndex) noexcept {
  for (OdEntry& e : entries_) {
    if (e.index >= firstIndex && e.index <= lastIndex) e.value = e.factory;
  }
}

}  // namespace mimetic::plant
