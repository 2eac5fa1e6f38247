// Teaching's demonstration recorder (issue 9): the frames the loop hands over between a start and
// a stop become one C3D file, written atomically, numbered after the newest file in the folder
// (nothing saved is overwritten), readable by the project's own C3D reader with the measured
// frame rate, the marker set's ids and the occlusions as they were; too-short and too-long
// demonstrations and an unwritable folder are reported, never fatal.
#include <gtest/gtest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "file_size_limit.hpp"
#include "mimetic/firmware/daemon/demonstration_recorder.hpp"
#include "mimetic/learning/mocap/c3d.hpp"
#include "mimetic/learning/mocap/marker_set.hpp"
#include "paths.hpp"

namespace mimetic::firmware::daemon {
namespace {

namespace fs = std::filesystem;

const mocap::MarkerSet& markerSet() {
  static const mocap::MarkerSet s = mocap::loadMarkerSet(mocap::defaultMarkerSetPath());
  return s;
}

fs::path freshFolder(const std::string& name) {
  const fs::path dir = fs::path(test::writeScratch(name + "/.keep", "")).parent_path();
  fs::remove(dir / ".keep");
  return dir;
}

// Frame `k` of a made-up demonstration at `rateHz`: marker i at (i, k, 1) cm, marker 3 occluded
// on odd frames.
RecorderItem frameItem(int k, double rateHz = 100.0) {
  RecorderItem item;
  item.kind = RecorderItem::Kind::Frame;
  hal::MocapFrame& f = item.frame;
  f.sequence = static_cast<std::uint32_t>(k);
  f.captureTimeNs = 5'000'000'000ULL + static_cast<std::uint64_t>(std::llround(k * 1e9 / rateHz));
  f.count = static_cast<std::uint16_t>(markerSet().markers.size());
  for (std::uint16_t i = 0; i < f.count; ++i) {
    f.markers[i].id = i;
    f.markers[i].visible = !(i == 3 && k % 2 == 1);
    f.markers[i].x = 0.01F * static_cast<float>(i);
    f.markers[i].y = 0.01F * static_cast<float>(k);
    f.markers[i].z = 0.01F;
  }
  return item;
}

RecorderItem marker(RecorderItem::Kind kind) {
  RecorderItem item;
  item.kind = kind;
  return item;
}

void record(RecorderRing& ring, DemonstrationRecorder& recorder, int frames,
            double rateHz = 100.0) {
  ASSERT_TRUE(ring.tryPush(marker(RecorderItem::Kind::Start)));
  for (int k = 0; k < frames; ++k) {
    ASSERT_TRUE(ring.tryPush(frameItem(k, rateHz)));
    if (ring.size() > 200) recorder.drain();
  }
  ASSERT_TRUE(ring.tryPush(marker(RecorderItem::Kind::Stop)));
  recorder.drain();
}

TEST(DemonstrationRecorder, WritesTheFramesAsAC3dWithTheMeasuredRate) {
  const fs::path dir = freshFolder("demo_basic");
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  DemonstrationRecorder recorder(markerSet(), *ring, o);
  EXPECT_EQ(recorder.nextFileName(), "demonstration-0001.c3d");
  record(*ring, recorder, 250, 120.0);

  const RecorderStatus s = recorder.status();
  EXPECT_EQ(s.saved, 1U);
  EXPECT_EQ(s.lastFrames, 250U);
  EXPECT_FALSE(s.recording);
  EXPECT_STREQ(s.error.data(), "");
  const fs::path file = dir / "demonstration-0001.c3d";
  EXPECT_EQ(std::string(s.lastFile.data()), file.string());
  ASSERT_TRUE(fs::exists(file));

  const mocap::MarkerSequence seq = mocap::readC3d(file.string());
  ASSERT_EQ(seq.frameCount(), 250);
  EXPECT_DOUBLE_EQ(seq.rateHz, 120.0);
  ASSERT_EQ(seq.markerCount(), static_cast<int>(markerSet().markers.size()));
  for (int i = 0; i < seq.markerCount(); ++i)
    EXPECT_EQ(seq.labels[static_cast<std::size_t>(i)],
              markerSet().markers[static_cast<std::size_t>(i)].id);
  EXPECT_NEAR(seq.position(100, 5).x(), 0.05, 1e-6);
  EXPECT_NEAR(seq.position(100, 5).y(), 1.00, 1e-6);
  EXPECT_NEAR(seq.position(100, 5).z(), 0.01, 1e-6);
  EXPECT_TRUE(seq.isVisible(100, 3));
  EXPECT_FALSE(seq.isVisible(101, 3));  // the occlusion stays an occlusion
  EXPECT_EQ(recorder.nextFileName(), "demonstration-0002.c3d");
}

TEST(DemonstrationRecorder, NumberingContinuesAfterTheNewestFileAndNeverOverwrites) {
  const fs::path dir = freshFolder("demo_numbering");
  std::ofstream(dir / "demonstration-0007.c3d") << "an earlier demonstration";
  std::ofstream(dir / "demonstration-notes.txt") << "not a demonstration";
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  {
    DemonstrationRecorder recorder(markerSet(), *ring, o);
    EXPECT_EQ(recorder.nextFileName(), "demonstration-0008.c3d");
    record(*ring, recorder, 20);
    record(*ring, recorder, 30);
    EXPECT_EQ(recorder.status().saved, 2U);
  }
  std::ifstream earlier(dir / "demonstration-0007.c3d");
  std::string text;
  std::getline(earlier, text);
  EXPECT_EQ(text, "an earlier demonstration");
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0008.c3d").string()).frameCount(), 20);
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0009.c3d").string()).frameCount(), 30);
  // A new recorder (the daemon restarted) continues after them.
  DemonstrationRecorder again(markerSet(), *ring, o);
  EXPECT_EQ(again.nextFileName(), "demonstration-0010.c3d");
}

TEST(DemonstrationRecorder, TooShortIsReportedAndNotSaved) {
  const fs::path dir = freshFolder("demo_short");
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  DemonstrationRecorder recorder(markerSet(), *ring, o);
  record(*ring, recorder, 1);
  const RecorderStatus s = recorder.status();
  EXPECT_EQ(s.saved, 0U);
  EXPECT_NE(std::string(s.error.data()).find("at least two mocap frames"), std::string::npos)
      << s.error.data();
  EXPECT_TRUE(fs::is_empty(dir));
  EXPECT_EQ(recorder.nextFileName(), "demonstration-0001.c3d");
}

TEST(DemonstrationRecorder, ALongerDemonstrationIsCutAtTheLimit) {
  const fs::path dir = freshFolder("demo_cut");
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  o.maxSeconds = 1.0;  // 100 frames at the nominal 100 Hz
  DemonstrationRecorder recorder(markerSet(), *ring, o);
  record(*ring, recorder, 130);
  const RecorderStatus s = recorder.status();
  EXPECT_EQ(s.lastFrames, 100U);
  EXPECT_EQ(s.cutFrames, 30U);
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0001.c3d").string()).frameCount(), 100);
}

TEST(DemonstrationRecorder, StopSavesTheOpenDemonstration) {
  const fs::path dir = freshFolder("demo_stop");
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  DemonstrationRecorder recorder(markerSet(), *ring, o);
  recorder.start();
  ASSERT_TRUE(ring->tryPush(marker(RecorderItem::Kind::Start)));
  for (int k = 0; k < 40; ++k) ASSERT_TRUE(ring->tryPush(frameItem(k)));
  recorder.stop();  // the daemon shuts down mid-demonstration: what was recorded is kept
  EXPECT_EQ(recorder.ownStatus().saved, 1U);
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0001.c3d").string()).frameCount(), 40);
}

TEST(DemonstrationRecorder, AFailedSaveIsReportedAndLeavesTheEarlierFilesAsTheyWere) {
  const fs::path dir = freshFolder("demo_full_disk");
  auto ring = std::make_unique<RecorderRing>();
  DemonstrationRecorderOptions o;
  o.directory = dir.string();
  DemonstrationRecorder recorder(markerSet(), *ring, o);
  record(*ring, recorder, 10);
  {
    const test::FileSizeLimit full(16);
    record(*ring, recorder, 10);
  }
  const RecorderStatus s = recorder.status();
  EXPECT_EQ(s.saved, 1U);
  EXPECT_NE(std::string(s.error.data()).find("demonstration-0002.c3d"), std::string::npos)
      << s.error.data();
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0001.c3d").string()).frameCount(), 10);
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename(), "demonstration-0001.c3d") << "left behind: " << e.path();
  // The next demonstration takes the number the failed one would have had.
  record(*ring, recorder, 12);
  EXPECT_EQ(mocap::readC3d((dir / "demonstration-0002.c3d").string()).frameCount(), 12);
  EXPECT_STREQ(recorder.status().error.data(), "");
}

}  // namespace
}  // namespace mimetic::firmware::daemon
