// The measurement journal: what is written comes back; a crash (SIGKILL) or a power
// loss (a file cut at any byte) loses nothing before the cut, and the recovery says so.
#include "daemon/journal.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "daemon/journal_reader.hpp"
#include "daemon/journal_recovery.hpp"
#include "tests/daemon/output_text.hpp"
#include "tests/daemon/temp_dir.hpp"

namespace gyrod::daemon {
namespace {

using namespace std::chrono_literals;
using testing::read_file;
using testing::TempDir;
namespace fs = std::filesystem;

MeasurementInfo info(const char* id) {
  MeasurementInfo i;
  i.id = MeasurementId(id);
  i.kind = MeasurementKind::gyro;
  i.started_utc = "2025-03-01T10:15:02Z";
  i.metadata.alpha_s_gon = Reading{307.2, std::nullopt};
  return i;
}

FrameRecord sample(const MeasurementInfo& i, std::int64_t seq) {
  FrameRecord f;
  f.seq = seq;
  f.t_s = 0.04 * static_cast<double>(seq);
  f.position_incr = 6.0 * std::cos(0.0139 * *f.t_s);
  f.position_px = 320.0 + 15.625 * *f.position_incr;
  f.measurement = i.id;
  f.fit.state = FitState::estimating;
  f.fit.mean_incr = 0.08 + 1e-6 * static_cast<double>(seq);
  f.fit.mean_sigma_incr = 0.01;
  return f;
}

TEST(Journal, WhatIsWrittenComesBack) {
  TempDir dir;
  DaemonStats stats;
  const auto i = info("20250301-101502-gyro");
  SummaryRecord summary;
  {
    Journal journal(dir.path(), 1s, stats);
    journal.open(i);
    for (int k = 0; k < 100; ++k) journal.sample(sample(i, k));
    MeasurementMetadata later;
    later.z_gon = Reading{12.5, 0.0005};
    journal.meta(i.id, later);
    summary.info = i;
    summary.info.metadata.z_gon = later.z_gon;
    summary.frames = 100;
    summary.fit = sample(i, 99).fit;
    summary.fit.state = FitState::converged;
    journal.close(summary);
  }
  const auto c = read_journal_file(dir / "journal/20250301-101502-gyro.ndjson", /*with_samples=*/true);
  ASSERT_TRUE(c.info);
  EXPECT_EQ(c.info->id, i.id);
  EXPECT_EQ(c.samples, 100);
  ASSERT_EQ(c.sample_list.size(), 100u);
  EXPECT_EQ(c.sample_list[42].seq, 42);
  EXPECT_EQ(c.sample_list[42].position_incr, sample(i, 42).position_incr);
  ASSERT_TRUE(c.summary);
  EXPECT_EQ(*c.summary, summary);
  EXPECT_EQ(c.valid_bytes, c.file_bytes);
  EXPECT_EQ(stats.journal_dropped.load(), 0u);
  EXPECT_FALSE(stats.journal_failed.load());

  // A finished result annotated later keeps its META.
  {
    Journal journal(dir.path(), 1s, stats);
    MeasurementMetadata note;
    note.notes = {{"2025-03-01T11:00:00Z", "checked"}};
    journal.meta(i.id, note);
  }
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.results.size(), 1u);
  // Appended to the notes the measurement had, never replacing them.
  ASSERT_FALSE(scan.results[0].info.metadata.notes.empty());
  EXPECT_EQ(scan.results[0].info.metadata.notes.back(), (Note{"2025-03-01T11:00:00Z", "checked"}));
  EXPECT_EQ(scan.results[0].info.metadata.notes.size(), summary.info.metadata.notes.size() + 1);
  EXPECT_EQ(scan.results[0].info.metadata.z_gon, summary.info.metadata.z_gon);
  EXPECT_TRUE(scan.recovered.empty());
}

// Writes an unfinished journal (as a crash leaves it) and returns the file's bytes.
std::string unfinished_journal(const TempDir& dir, int samples) {
  DaemonStats stats;
  const auto i = info("20250301-101502-gyro");
  {
    Journal journal(dir.path(), 50ms, stats);
    journal.open(i);
    for (int k = 0; k < samples; ++k) journal.sample(sample(i, k));
    // Destroyed without close(): the file ends after the last sync, like a SIGKILL.
  }
  return read_file(dir / "journal/20250301-101502-gyro.ndjson");
}

TEST(JournalRecovery, EveryCutOfTheLastRecordLosesOnlyThatRecord) {
  TempDir source;
  const std::string full = unfinished_journal(source, 20);
  ASSERT_EQ(full.back(), '\n');
  const std::size_t last_begin = full.rfind('\n', full.size() - 2) + 1;
  const auto whole = read_journal_file(source / "journal/20250301-101502-gyro.ndjson");
  ASSERT_FALSE(whole.summary);
  for (std::size_t cut = last_begin; cut <= full.size(); ++cut) {
    TempDir dir;
    fs::create_directories(dir / "journal");
    const std::string path = dir / "journal/20250301-101502-gyro.ndjson";
    std::ofstream(path, std::ios::binary) << full.substr(0, cut);
    const auto scan = scan_and_recover(dir / "journal");
    ASSERT_EQ(scan.recovered.size(), 1u) << "cut at " << cut;
    const bool intact = cut == full.size();
    EXPECT_EQ(scan.recovered[0].discarded_bytes, intact ? 0u : cut - last_begin) << cut;
    EXPECT_TRUE(scan.recovered[0].damaged_copy.empty()) << "a torn last line is not damage";
    ASSERT_EQ(scan.results.size(), 1u);
    const SummaryRecord& r = scan.results[0];
    EXPECT_EQ(r.end, EndReason::recovered);
    // The last record here is the FIT line of the final sync: cutting it loses the
    // latest fit, never a sample.
    EXPECT_EQ(r.frames, 20) << cut;
    EXPECT_EQ(r.info.metadata.alpha_s_gon->value, 307.2);
    // The file is whole again, and a second start finds nothing to recover.
    const auto after = read_journal_file(path);
    EXPECT_EQ(after.valid_bytes, after.file_bytes) << cut;
    ASSERT_TRUE(after.summary);
    EXPECT_TRUE(after.recovered);
    EXPECT_TRUE(scan_and_recover(dir / "journal").recovered.empty()) << cut;
  }
}

TEST(JournalRecovery, EveryCutOfASampleKeepsTheSamplesBeforeIt) {
  TempDir source;
  const std::string full = unfinished_journal(source, 10);
  // Find the last SAMPLE line and cut inside it.
  const std::size_t sample_begin = full.rfind("{\"class\":\"SAMPLE\"");
  const std::size_t sample_end = full.find('\n', sample_begin) + 1;
  for (std::size_t cut = sample_begin; cut < sample_end; ++cut) {
    TempDir dir;
    fs::create_directories(dir / "journal");
    std::ofstream(dir / "journal/20250301-101502-gyro.ndjson", std::ios::binary) << full.substr(0, cut);
    const auto scan = scan_and_recover(dir / "journal");
    ASSERT_EQ(scan.results.size(), 1u);
    EXPECT_EQ(scan.results[0].frames, 9) << cut;
    EXPECT_FALSE(scan.results[0].fit.mean_incr.has_value()) << "a fit from after the cut";
  }
}

TEST(JournalRecovery, AFileCutInsideItsHeaderIsSetAside) {
  TempDir source;
  const std::string full = unfinished_journal(source, 3);
  const std::size_t header_end = full.find('\n');
  TempDir dir;
  fs::create_directories(dir / "journal");
  std::ofstream(dir / "journal/x.ndjson", std::ios::binary) << full.substr(0, header_end / 2);
  const auto scan = scan_and_recover(dir / "journal");
  EXPECT_TRUE(scan.results.empty());
  ASSERT_EQ(scan.unreadable.size(), 1u);
  EXPECT_TRUE(fs::exists(dir / "journal/x.ndjson.unreadable"));
}

TEST(JournalRecovery, GarbageEndsTheValidPart) {
  TempDir source;
  std::string full = unfinished_journal(source, 10);
  const std::size_t fifth = [&] {
    std::size_t at = 0;
    for (int k = 0; k < 6; ++k) at = full.find('\n', at) + 1;  // header + 5 samples
    return at;
  }();
  full.insert(fifth, "\0\0\0\0garbage\n", 12);
  TempDir dir;
  fs::create_directories(dir / "journal");
  std::ofstream(dir / "journal/20250301-101502-gyro.ndjson", std::ios::binary) << full;
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.results.size(), 1u);
  EXPECT_EQ(scan.results[0].frames, 5);
  // More than a torn line was cut: the original is kept whole.
  ASSERT_EQ(scan.recovered.size(), 1u);
  EXPECT_EQ(scan.recovered[0].damaged_copy, dir / "journal/20250301-101502-gyro.ndjson.damaged");
  EXPECT_EQ(read_file(scan.recovered[0].damaged_copy), full);
}

TEST(JournalRecovery, AJournalStillBeingWrittenIsLeftAlone) {
  TempDir dir;
  DaemonStats stats;
  Journal journal(dir.path(), 50ms, stats);
  const auto i = info("20250301-101502-gyro");
  journal.open(i);
  journal.sample(sample(i, 0));
  const std::string path = journal.path_of(i.id);
  for (int k = 0; k < 200 && !fs::exists(path); ++k) std::this_thread::sleep_for(5ms);
  std::this_thread::sleep_for(100ms);
  const auto scan = scan_and_recover(journal.directory());
  EXPECT_TRUE(scan.results.empty());
  EXPECT_TRUE(scan.recovered.empty());
}

// A child process writes a measurement and is killed with SIGKILL mid-way: every
// sample it had written is recovered (the page cache survives a SIGKILL; only a power
// loss is limited to the last fdatasync).
TEST(JournalRecovery, SigkillMidMeasurement) {
  TempDir dir;
  const auto i = info("20250301-101502-gyro");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    DaemonStats stats;
    Journal journal(dir.path(), 200ms, stats);
    journal.open(i);
    for (std::int64_t k = 0;; ++k) {
      journal.sample(sample(i, k));
      std::this_thread::sleep_for(200us);
    }
  }
  const std::string path = dir / "journal/20250301-101502-gyro.ndjson";
  std::size_t lines_seen = 0;
  for (int k = 0; k < 1000 && lines_seen < 300; ++k) {
    std::this_thread::sleep_for(5ms);
    const std::string text = read_file(path);
    lines_seen = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
  }
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GE(lines_seen, 300u) << "the child did not write";
  const auto before = read_journal_file(path, true);
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.recovered.size(), 1u);
  EXPECT_EQ(scan.recovered[0].samples, before.samples);
  EXPECT_GE(before.samples + 2, static_cast<std::int64_t>(lines_seen) - 1) << "samples lost";  // header and FIT lines
  for (std::size_t k = 0; k < before.sample_list.size(); ++k)
    ASSERT_EQ(before.sample_list[k].seq, static_cast<std::int64_t>(k));
  ASSERT_EQ(scan.results.size(), 1u);
  EXPECT_EQ(scan.results[0].frames, before.samples);
  EXPECT_EQ(scan.results[0].end, EndReason::recovered);
}

}  // namespace
}  // namespace gyrod::daemon
