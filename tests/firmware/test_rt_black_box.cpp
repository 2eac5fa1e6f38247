// BlackBox: the dump holds the last N records in order after wrap-around, with a header naming
// the version and reason; snapshots taken while the loop records are contiguous and whole.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "mimetic/firmware/build_info.hpp"
#include "mimetic/firmware/rt/black_box.hpp"

namespace fs = std::filesystem;
namespace rt = mimetic::firmware::rt;

namespace {

struct Sample {
  std::uint64_t tick = 0;
  double q = 0.0;
  float tau = 0.0F;  // 20 bytes: the last 64-bit word is partly padding
};

struct Wide {
  std::array<std::uint64_t, 12> fields{};
};

fs::path scratchDir() {
  std::string pattern = (fs::temp_directory_path() / "mimetic-bb-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) throw std::system_error(errno, std::generic_category());
  return pattern;
}

std::vector<std::string> lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST(BlackBox, DumpAfterWrapAroundHoldsLastNRecordsInOrder) {
  constexpr std::size_t kN = 16;
  auto box = std::make_unique<rt::BlackBox<Sample, kN>>();
  for (std::uint64_t i = 0; i < 40; ++i) {
    box->record({i, static_cast<double>(i) * 0.5, static_cast<float>(i)});
  }
  EXPECT_EQ(box->recorded(), 40U);
  ASSERT_TRUE(box->requestDump(7));

  const fs::path dir = scratchDir();
  rt::BlackBoxFileOptions options;
  options.directory = dir;
  options.columns = "tick,q,tau";
  options.reasonName = [](std::uint32_t code) { return code == 7 ? "overrun fault" : "?"; };
  rt::BlackBoxWriter<Sample, kN> writer(*box, options, [](std::string& out, const Sample& s) {
    out += std::to_string(s.tick) + ',' + std::to_string(s.q) + ',' + std::to_string(s.tau);
  });
  EXPECT_EQ(writer.serviceOnce(), 1U);
  EXPECT_EQ(writer.serviceOnce(), 0U);  // the request was consumed
  ASSERT_FALSE(writer.lastPath().empty());
  EXPECT_EQ(writer.lastPath().parent_path(), dir);

  const std::vector<std::string> text = lines(writer.lastPath());
  ASSERT_EQ(text.size(), 2 + kN);
  EXPECT_EQ(text[0].rfind("# mimetic ", 0), 0U) << text[0];
  EXPECT_NE(text[0].find(mimetic::firmware::version()), std::string::npos);
  EXPECT_NE(text[0].find("reason 7 (overrun fault)"), std::string::npos) << text[0];
  EXPECT_NE(text[0].find("requested at record 40"), std::string::npos);
  EXPECT_NE(text[0].find("records 24..39"), std::string::npos);
  EXPECT_NE(text[0].find("written 20"), std::string::npos);  // an ISO date follows
  EXPECT_EQ(text[1], "index,tick,q,tau");
  for (std::size_t k = 0; k < kN; ++k) {
    const std::uint64_t i = 24 + k;
    std::istringstream row(text[2 + k]);
    std::string index;
    std::string tick;
    std::getline(row, index, ',');
    std::getline(row, tick, ',');
    EXPECT_EQ(index, std::to_string(i));
    EXPECT_EQ(tick, std::to_string(i));
  }
  fs::remove_all(dir);
}

TEST(BlackBox, FewerRecordsThanCapacityAndEmpty) {
  auto box = std::make_unique<rt::BlackBox<Sample, 8>>();
  std::vector<Sample> out;
  EXPECT_EQ(box->snapshot(out), 0U);
  EXPECT_TRUE(out.empty());
  for (std::uint64_t i = 0; i < 3; ++i) box->record({i, 0.0, 0.0F});
  EXPECT_EQ(box->snapshot(out), 0U);
  ASSERT_EQ(out.size(), 3U);
  EXPECT_EQ(out[2].tick, 2U);
}

TEST(BlackBox, PendingRequestQueueIsBoundedAndCountsDrops) {
  auto box = std::make_unique<rt::BlackBox<Sample, 4>>();
  int accepted = 0;
  for (std::uint32_t r = 0; r < 20; ++r) accepted += box->requestDump(r) ? 1 : 0;
  EXPECT_EQ(accepted, 8);
  EXPECT_EQ(box->droppedRequests(), 12U);
  rt::DumpRequest request;
  ASSERT_TRUE(box->takeRequest(request));
  EXPECT_EQ(request.reason, 0U);  // oldest first
}

TEST(BlackBox, SnapshotsDuringRecordingAreContiguousAndWhole) {
  constexpr std::size_t kN = 256;
  constexpr std::uint64_t kRecords = 300'000;
  auto box = std::make_unique<rt::BlackBox<Wide, kN>>();
  std::atomic<bool> done{false};
  std::thread loop([&] {
    for (std::uint64_t i = 0; i < kRecords; ++i) {
      Wide w;
      w.fields.fill(i);
      box->record(w);
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t snapshots = 0;
  std::uint64_t bad = 0;
  std::vector<Wide> out;
  while (!done.load(std::memory_order_acquire) || snapshots == 0) {
    const std::uint64_t first = box->snapshot(out);
    ++snapshots;
    for (std::size_t k = 0; k < out.size(); ++k) {
      for (std::uint64_t f : out[k].fields) bad += f == first + k ? 0 : 1;
    }
  }
  loop.join();
  EXPECT_EQ(bad, 0U);
  const std::uint64_t first = box->snapshot(out);
  EXPECT_EQ(first, kRecords - kN);
  ASSERT_EQ(out.size(), kN);
  EXPECT_EQ(out.back().fields[0], kRecords - 1);
}
