// The emulated drives' object dictionary on its own: lookup of every entry and of missing ones
// (the hashed find must agree with the entries added, whatever their keys' collisions), the
// SDO abort codes, masking, reset and the configure-time errors.
#include <gtest/gtest.h>

#include <stdexcept>

#include "mimetic/hal/canopen/sdo.hpp"
#include "mimetic/plant/object_dictionary.hpp"

namespace mimetic::plant {
namespace {

using hal::canopen::SdoAbort;

constexpr std::uint32_t code(SdoAbort a) {
  return static_cast<std::uint32_t>(a);
}

TEST(ObjectDictionary, FindsEveryEntryAndNothingElse) {
  // A drive-sized dictionary and a large one: 4 and 200 sub-indices per index, over indices
  // that share low bits (a poor hash would put them in the same slots).
  for (const int subs : {4, 200}) {
    ObjectDictionary od;
    for (int i = 0; i < 16; ++i) {
      for (int s = 0; s < subs; ++s) {
        const auto index = static_cast<std::uint16_t>(0x1600 + 0x100 * i);
        od.add(index, static_cast<std::uint8_t>(s), 4, OdAccess::ReadWrite,
               static_cast<std::uint32_t>(index) << 8 | static_cast<std::uint32_t>(s));
      }
    }
    od.seal();
    ASSERT_EQ(od.size(), static_cast<std::size_t>(16 * subs));
    for (int i = 0; i < 16; ++i) {
      const auto index = static_cast<std::uint16_t>(0x1600 + 0x100 * i);
      for (int s = 0; s < 256; ++s) {
        const OdEntry* e = od.find(index, static_cast<std::uint8_t>(s));
        if (s < subs) {
          ASSERT_NE(e, nullptr) << std::hex << index << ":" << s;
          EXPECT_EQ(e->index, index);
          EXPECT_EQ(e->subIndex, s);
          EXPECT_EQ(e->value,
                    static_cast<std::uint32_t>(index) << 8 | static_cast<std::uint32_t>(s));
        } else {
          EXPECT_EQ(e, nullptr) << std::hex << index << ":" << s;
        }
      }
      EXPECT_EQ(od.find(static_cast<std::uint16_t>(index + 1), 0), nullptr);
    }
  }
}

TEST(ObjectDictionary, AnEmptyOrUnsealedDictionaryFindsNothing) {
  ObjectDictionary od;
  EXPECT_EQ(od.find(0x1000, 0), nullptr);
  od.add(0x1000, 0, 4, OdAccess::Const, 0x20192);
  EXPECT_EQ(od.find(0x1000, 0), nullptr) << "lookups start at seal()";
  od.seal();
  ASSERT_NE(od.find(0x1000, 0), nullptr);
  EXPECT_EQ(od.get(0x1000, 0), 0x20192u);
}

TEST(ObjectDictionary, SetMasksToTheEntrySizeAndResetRestoresTheFactoryValues) {
  ObjectDictionary od;
  od.add(0x1017, 0, 2, OdAccess::ReadWrite, 100);
  od.add(0x6060, 0, 1, OdAccess::ReadWrite, 8);
  od.add(0x607A, 0, 4, OdAccess::ReadWrite, 0);
  od.seal();
  EXPECT_TRUE(od.set(0x1017, 0, 0x12345));
  EXPECT_EQ(od.get(0x1017, 0), 0x2345u);
  EXPECT_TRUE(od.set(0x6060, 0, 0xFFFFFFFD));  // INTEGER8 -3
  EXPECT_EQ(od.get(0x6060, 0), 0xFDu);
  EXPECT_TRUE(od.set(0x607A, 0, 0xFFFFFFFF));
  EXPECT_FALSE(od.set(0x607B, 0, 1)) << "a missing entry";
  od.reset(0x1000, 0x1FFF);  // reset communication
  EXPECT_EQ(od.get(0x1017, 0), 100u);
  EXPECT_EQ(od.get(0x6060, 0), 0xFDu) << "outside the range: kept";
  od.reset(0x0000, 0xFFFF);  // reset node
  EXPECT_EQ(od.get(0x6060, 0), 8u);
  EXPECT_EQ(od.get(0x607A, 0), 0u);
}

TEST(ObjectDictionary, SdoAccessChecksGiveTheAbortCodes) {
  ObjectDictionary od;
  od.add(0x1018, 0, 1, OdAccess::Const, 4);
  od.add(0x1018, 1, 4, OdAccess::Const, 0x1234);
  od.add(0x6041, 0, 2, OdAccess::ReadOnly, 0);
  od.add(0x6040, 0, 2, OdAccess::ReadWrite, 0, OdMappable::Rpdo);
  od.seal();
  EXPECT_EQ(od.checkRead(0x1018, 1), 0u);
  EXPECT_EQ(od.checkRead(0x1018, 7), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(od.checkRead(0x2000, 0), code(SdoAbort::NoObject));
  EXPECT_TRUE(od.hasIndex(0x1018));
  EXPECT_FALSE(od.hasIndex(0x1019));
  EXPECT_EQ(od.checkWrite(0x6040, 0, 2), 0u);
  EXPECT_EQ(od.checkWrite(0x6040, 0, 0), 0u) << "size not indicated";
  EXPECT_EQ(od.checkWrite(0x6040, 0, 4), code(SdoAbort::LengthMismatch));
  EXPECT_EQ(od.checkWrite(0x6041, 0, 2), code(SdoAbort::ReadOnly));
  EXPECT_EQ(od.checkWrite(0x1018, 1, 4), code(SdoAbort::ReadOnly));
  EXPECT_EQ(od.checkWrite(0x6040, 1, 2), code(SdoAbort::NoSubIndex));
  EXPECT_EQ(od.checkWrite(0x6042, 0, 2), code(SdoAbort::NoObject));
}

TEST(ObjectDictionary, ConfigureTimeErrorsNameTheObject) {
  ObjectDictionary od;
  od.add(0x1017, 0, 2, OdAccess::ReadWrite, 100);
  try {
    od.add(0x1017, 0, 2, OdAccess::ReadWrite, 100);
    FAIL() << "a duplicate was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "object 0x1017:00 defined twice");
  }
  try {
    od.add(0x1018, 0, 3, OdAccess::Const, 0);
    FAIL() << "a 3-byte entry was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "object 0x1018:00: size must be 1, 2 or 4");
  }
  od.seal();
  EXPECT_THROW(od.add(0x1019, 0, 1, OdAccess::Const, 0), std::logic_error);
}

}  // namespace
}  // namespace mimetic::plant
