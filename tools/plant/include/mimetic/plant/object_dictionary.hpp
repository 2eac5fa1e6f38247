#pragma once
// A CANopen object dictionary (CiA 301 7.4) for the emulated drives: entries of 1, 2 or 4
// bytes addressed by index and sub-index, with their access type, PDO mappability and the
// factory value that NMT reset communication (0x1000-0x1FFF) or reset node (all) restores.
// Built once at configure time (allocates); every access afterwards is noexcept and
// allocation-free: an open-addressing hash of the keys, since a drive looks up some fifty
// entries a cycle (PDO mappings, statusword, positions) and a binary search over its sixty
// entries was more than half of the simulated robot's step.
//
// Values are stored as the raw little-endian bit pattern zero-extended to 32 bits (an INTEGER8
// of -3 is 0xFD), exactly as an expedited SDO transfers it.

#include <cstdint>
#include <limits>
#include <vector>

namespace mimetic::plant {

enum class OdAccess : std::uint8_t {
  ReadOnly,   ///< written by the device only (statusword, position actual, ...)
  ReadWrite,  ///< written by SDO (and by PDO when mappable)
  Const,      ///< never changes (device type, identity)
};

/// Which PDO direction an object may be mapped into.
enum class OdMappable : std::uint8_t { No, Rpdo, Tpdo };

struct OdEntry {
  std::uint16_t index = 0;
  std::uint8_t subIndex = 0;
  std::uint8_t size = 4;  ///< bytes: 1, 2 or 4
  OdAccess access = OdAccess::ReadWrite;
  OdMappable mappable = OdMappable::No;
  std::uint32_t value = 0;    ///< raw bits, zero-extended
  std::uint32_t factory = 0;  ///< restored by reset()
};

/// Key of an entry: index << 8 | sub-index.
constexpr std::uint32_t odKey(std::uint16_t index, std::uint8_t subIndex) noexcept {
  return static_cast<std::uint32_t>(index) << 8 | subIndex;
}

class ObjectDictionary {
 public:
  /// Adds an entry with value = factory (configure time; throws std::invalid_argument for a
  /// duplicate entry or a size other than 1, 2, 4). Call seal() after the last add.
  void add(std::uint16_t index, std::uint8_t subIndex, std::uint8_t size, OdAccess access,
           std::uint32_t factory, OdMappable mappable = OdMappable::No);
  /// Sorts the entries for lookup; no add() afterwards.
  void seal();

  /// The entry, or nullptr. Real-time safe.
  const OdEntry* find(std::uint16_t index, std::uint8_t subIndex) const noexcept;
  /// True when any sub-index of `index` exists (decides NoObject vs NoSubIndex). Real-time safe.
  bool hasIndex(std::uint16_t index) const noexcept;

  /// The value of an existing entry (0 for a missing one). Real-time safe.
  std::uint32_t get(std::uint16_t index, std::uint8_t subIndex) const noexcept;
  /// Sets an existing entry regardless of its access type (the device's own writes); the value
  /// is masked to the entry's size. Returns false for a missing entry. Real-time safe.
  bool set(std::uint16_t index, std::uint8_t subIndex, std::uint32_t value) noexcept;

  /// SDO abort code of reading the entry (0: allowed): NoObject, NoSubIndex. Real-time safe.
  std::uint32_t checkRead(std::uint16_t index, std::uint8_t subIndex) const noexcept;
  /// SDO abort code of writing `size` bytes (0: size not indicated) to the entry (0: allowed):
  /// NoObject, NoSubIndex, ReadOnly, LengthMismatch. Real-time safe.
  std::uint32_t checkWrite(std::uint16_t index, std::uint8_t subIndex,
                           std::uint8_t size) const noexcept;

  /// Restores the factory values of the entries with firstIndex <= index <= lastIndex
  /// (reset communication: 0x1000..0x1FFF; reset node: all). Real-time safe.
  void reset(std::uint16_t firstIndex, std::uint16_t lastIndex) noexcept;

  std::size_t size() const noexcept { return entries_.size(); }

 private:
  OdEntry* findMutable(std::uint16_t index, std::uint8_t subIndex) noexcept;
  /// The first slot to probe for `key`.
  std::size_t home(std::uint32_t key) const noexcept;

  static constexpr std::uint16_t kEmptySlot = std::numeric_limits<std::uint16_t>::max();
  struct Slot {
    std::uint32_t key = 0;
    std::uint16_t entry = kEmptySlot;  ///< index into entries_
  };

  std::vector<OdEntry> entries_;  // sorted by key once sealed (reset and hasIndex scan it)
  std::vector<Slot> slots_;       // a power of two, at most a quarter full: short probes
  unsigned slotShift_ = 32;       // 32 - log2(slots_.size()), for the multiplicative hash
  bool sealed_ = false;
};

}  // namespace mimetic::plant
