// The measurement journal: what is written comes back; a crash (SIGKILL) or a power
// loss (a file cut at any byte) loses nothing before the cut, and the recovery says so.
#include "daemon/journal.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "daemon/journal_reader.hpp"
#include "daemon/journal_recovery.hpp"
#include "daemon/record_serializer.hpp"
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

// Writes `text` as the journal's only file and recovers it; one result, recovered.
JournalScan recover_one(const TempDir& dir, const std::string& text) {
  fs::create_directories(dir / "journal");
  std::ofstream(dir / "journal/20250301-101502-gyro.ndjson", std::ios::binary) << text;
  auto scan = scan_and_recover(dir / "journal");
  EXPECT_EQ(scan.results.size(), 1u);
  EXPECT_EQ(scan.recovered.size(), 1u);
  if (scan.results.empty()) scan.results.emplace_back();
  if (scan.recovered.empty()) scan.recovered.emplace_back();
  return scan;
}

// Damage in the middle (here garbage; in an older gyrod a line torn by a full disk) is
// skipped: the records after it count, and nothing of the file is cut or lost.
TEST(JournalRecovery, GarbageInTheMiddleIsSkipped) {
  TempDir source;
  std::string full = unfinished_journal(source, 10);
  const std::size_t fifth = [&] {
    std::size_t at = 0;
    for (int k = 0; k < 6; ++k) at = full.find('\n', at) + 1;  // header + 5 samples
    return at;
  }();
  full.insert(fifth, "\0\0\0\0garbage\n", 12);
  TempDir dir;
  const auto scan = recover_one(dir, full);
  EXPECT_EQ(scan.results[0].frames, 10);
  EXPECT_TRUE(scan.recovered[0].damaged_copy.empty()) << "nothing was cut";
  const std::string after = read_file(dir / "journal/20250301-101502-gyro.ndjson");
  EXPECT_EQ(after.substr(0, full.size()), full) << "the recovery only appends";
}

// Garbage after the last good line is more than a torn line: it is cut off, and the
// original is kept whole first.
TEST(JournalRecovery, DamageAtTheEndIsCutAndTheOriginalKept) {
  TempDir source;
  std::string full = unfinished_journal(source, 10);
  full.append("\0\0garbage\nmore garbage\n", 23);
  TempDir dir;
  const auto scan = recover_one(dir, full);
  EXPECT_EQ(scan.results[0].frames, 10);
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

// A disk that fills up: pwrite takes at most `room` more bytes (a short write, then
// ENOSPC), as a real full filesystem does.
struct FillingDisk {
  std::atomic<std::int64_t> room{std::numeric_limits<std::int64_t>::max()};
  std::atomic<int> refused{0};
  JournalFileSystem io() {
    JournalFileSystem fs;
    fs.pwrite = [this](int fd, const void* data, std::size_t size, off_t offset) -> ssize_t {
      const std::int64_t left = room.load();
      if (left <= 0) {
        ++refused;
        errno = ENOSPC;
        return -1;
      }
      const auto n = static_cast<std::size_t>(std::min<std::int64_t>(left, static_cast<std::int64_t>(size)));
      const ssize_t written = ::pwrite(fd, data, n, offset);
      if (written > 0) room -= written;
      return written;
    };
    return fs;
  }
};

bool every_line_complete_and_valid(const std::string& text) {
  if (!text.empty() && text.back() != '\n') return false;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (!nlohmann::json::accept(text.substr(begin, end - begin))) return false;
    begin = end + 1;
  }
  return true;
}

// Hardening: a measurement running while the state filesystem filled up tore the
// journal ("position":5.6{"class":"SAMPLE",...); after space returned and a restart,
// recovery cut the file there and the stopped measurement came back as `recovered`
// with a fraction of its frames. Now: whole records or nothing, the records wait in
// memory, and everything is written when the disk takes it again.
TEST(Journal, AFullDiskNeverTearsALineAndLosesNothing) {
  TempDir dir;
  DaemonStats stats;
  FillingDisk disk;
  const auto i = info("20250301-101502-gyro");
  const std::string path = dir / "journal/20250301-101502-gyro.ndjson";
  {
    Journal journal(dir.path(), 20ms, stats, 4096, disk.io());
    journal.open(i);
    for (int k = 0; k < 200; ++k) journal.sample(sample(i, k));
    for (int k = 0; k < 200 && read_file(path).find("\"seq\":199") == std::string::npos; ++k) {
      std::this_thread::sleep_for(10ms);
    }
    disk.room = 1000;  // a few more records fit, then the disk is full
    for (int k = 200; k < 600; ++k) {
      journal.sample(sample(i, k));
      if (k % 20 == 0) std::this_thread::sleep_for(5ms);  // several writes, several short ones
    }
    for (int k = 0; k < 300 && (disk.refused.load() < 2 || !stats.journal_failed.load()); ++k) {
      std::this_thread::sleep_for(10ms);
    }
    EXPECT_TRUE(stats.journal_failed.load()) << "a full disk is reported";
    const std::string while_full = read_file(path);
    EXPECT_TRUE(every_line_complete_and_valid(while_full)) << "torn: ..." << while_full.substr(while_full.size() - 80);
    SummaryRecord summary;
    summary.info = i;
    summary.end = EndReason::stopped;
    summary.frames = 600;
    journal.close(summary);  // the measurement ends while the disk is still full
    std::this_thread::sleep_for(100ms);
    EXPECT_TRUE(every_line_complete_and_valid(read_file(path)));
    disk.room = std::numeric_limits<std::int64_t>::max();  // space returns
    for (int k = 0; k < 500 && stats.journal_failed.load(); ++k) std::this_thread::sleep_for(10ms);
    EXPECT_FALSE(stats.journal_failed.load()) << "the journal stays failing after space returned";
  }
  const std::string text = read_file(path);
  EXPECT_TRUE(every_line_complete_and_valid(text));
  EXPECT_NE(text.find("\"class\":\"SUSPENDED\""), std::string::npos) << "the file says what happened";
  const auto c = read_journal_file(path, true);
  ASSERT_TRUE(c.summary) << "the SUMMARY written after space returned counts";
  EXPECT_EQ(c.summary->end, EndReason::stopped);
  ASSERT_EQ(c.sample_list.size(), 600u) << "samples lost";
  for (std::size_t k = 0; k < c.sample_list.size(); ++k) ASSERT_EQ(c.sample_list[k].seq, static_cast<std::int64_t>(k));
  EXPECT_EQ(c.damaged_lines, 0);
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.results.size(), 1u);
  EXPECT_EQ(scan.results[0].end, EndReason::stopped);
  EXPECT_TRUE(scan.recovered.empty());
}

// The disk is full already when a measurement starts: its file cannot even be
// created. It is created, header first, as soon as the disk takes it.
TEST(Journal, AFileTheFullDiskCouldNotCreateIsCreatedLater) {
  TempDir dir;
  DaemonStats stats;
  FillingDisk disk;
  JournalFileSystem io = disk.io();
  io.create = [&disk](int directory, const char* name) {
    if (disk.room.load() <= 0) {
      errno = ENOSPC;
      return -1;
    }
    return ::openat(directory, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0640);
  };
  const auto i = info("20250301-101502-gyro");
  const std::string path = dir / "journal/20250301-101502-gyro.ndjson";
  disk.room = 0;
  {
    Journal journal(dir.path(), 20ms, stats, 4096, io);
    journal.open(i);
    for (int k = 0; k < 100; ++k) journal.sample(sample(i, k));
    for (int k = 0; k < 200 && !stats.journal_failed.load(); ++k) std::this_thread::sleep_for(10ms);
    EXPECT_TRUE(stats.journal_failed.load());
    EXPECT_FALSE(fs::exists(path));
    disk.room = std::numeric_limits<std::int64_t>::max();
    for (int k = 0; k < 300 && stats.journal_failed.load(); ++k) std::this_thread::sleep_for(10ms);
    EXPECT_FALSE(stats.journal_failed.load());
    SummaryRecord summary;
    summary.info = i;
    summary.end = EndReason::stopped;
    journal.close(summary);
  }
  const auto c = read_journal_file(path, true);
  ASSERT_TRUE(c.info) << "no header";
  EXPECT_EQ(c.sample_list.size(), 100u);
  EXPECT_TRUE(c.summary);
}

// A gyrod that stops while the disk is still full: the file ends with a complete
// record (the recovery then finishes it), nothing half written.
TEST(Journal, StoppingWhileTheDiskIsFullLeavesAFileTheRecoveryFinishes) {
  TempDir dir;
  DaemonStats stats;
  FillingDisk disk;
  const auto i = info("20250301-101502-gyro");
  {
    Journal journal(dir.path(), 20ms, stats, 4096, disk.io());
    journal.open(i);
    for (int k = 0; k < 50; ++k) journal.sample(sample(i, k));
    std::this_thread::sleep_for(100ms);
    disk.room = 333;
    for (int k = 50; k < 100; ++k) journal.sample(sample(i, k));
    std::this_thread::sleep_for(100ms);
  }
  const std::string path = dir / "journal/20250301-101502-gyro.ndjson";
  EXPECT_TRUE(every_line_complete_and_valid(read_file(path)));
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.recovered.size(), 1u);
  EXPECT_GE(scan.results[0].frames, 50);
  EXPECT_EQ(scan.recovered[0].discarded_bytes, 0u) << "nothing torn to cut";
}

// Hardening: a SUMMARY after a line torn by an older gyrod used to be ignored (the
// recovery cut the file at the tear and recovered a fraction of the measurement).
TEST(JournalRecovery, ASummaryAfterATornLineCounts) {
  TempDir source;
  const std::string full = unfinished_journal(source, 10);
  // Tear the 6th sample in the middle and glue the rest on, as a full disk did.
  std::size_t sixth = 0;
  for (int k = 0; k < 6; ++k) sixth = full.find('\n', sixth) + 1;  // header + 5 samples
  const std::size_t torn_at = full.find("\"position\"", sixth) + 15;
  std::string damaged = full.substr(0, torn_at) + full.substr(full.find('\n', sixth) + 1);
  SummaryRecord summary;
  summary.info = info("20250301-101502-gyro");
  summary.ended_utc = "2025-03-01T10:30:00Z";
  summary.end = EndReason::stopped;
  summary.frames = 3557;
  JsonWriter w;
  write_summary(w, summary);
  damaged += std::string(w.view());
  TempDir dir;
  fs::create_directories(dir / "journal");
  std::ofstream(dir / "journal/20250301-101502-gyro.ndjson", std::ios::binary) << damaged;
  const auto c = read_journal_file(dir / "journal/20250301-101502-gyro.ndjson");
  EXPECT_EQ(c.samples, 9) << "the sample glued to the torn one is read";
  EXPECT_EQ(c.damaged_lines, 1);
  const auto scan = scan_and_recover(dir / "journal");
  ASSERT_EQ(scan.results.size(), 1u);
  EXPECT_EQ(scan.results[0].end, EndReason::stopped);
  EXPECT_EQ(scan.results[0].frames, 3557);
  EXPECT_TRUE(scan.recovered.empty()) << "a complete measurement was 'recovered'";
}

// Annotations of a finished result are gathered per sync interval: a flood of them
// costs one open, write and sync per interval, and the running measurement loses nothing.
TEST(Journal, AnnotationsOfAFinishedResultAreBatched) {
  TempDir dir;
  DaemonStats stats;
  std::atomic<int> writes_to_old{0};
  std::atomic<int> old_fd{-1};
  JournalFileSystem io;
  io.pwrite = [&](int fd, const void* data, std::size_t size, off_t offset) {
    if (std::string_view(static_cast<const char*>(data), std::min<std::size_t>(size, 40)).find("META") !=
        std::string_view::npos) {
      ++writes_to_old;
    }
    return ::pwrite(fd, data, size, offset);
  };
  const auto old_info = info("20250301-101502-gyro");
  const auto now_info = info("20250301-111502-gyro");
  {
    Journal journal(dir.path(), 100ms, stats, 4096, io);
    journal.open(old_info);
    SummaryRecord s;
    s.info = old_info;
    journal.close(s);
    journal.open(now_info);
    MeasurementMetadata note;
    note.notes.push_back(Note{"", std::string(1000, 'n')});
    for (int k = 0; k < 2000; ++k) {
      journal.meta(old_info.id, note);
      if (k % 4 == 0) journal.sample(sample(now_info, k / 4));
    }
  }
  (void)old_fd;
  const auto old_file = read_journal_file(dir / "journal/20250301-101502-gyro.ndjson");
  EXPECT_EQ(old_file.annotations, 2000);
  EXPECT_LE(writes_to_old.load(), 20) << "one write per sync interval, not one per annotation";
  EXPECT_EQ(read_journal_file(dir / "journal/20250301-111502-gyro.ndjson").samples, 500);
  EXPECT_EQ(stats.journal_dropped.load(), 0u);
}

// The state directory is checked as the socket's is; links in it are not followed.
TEST(Journal, TheStateDirectoryMustBeGyrodsOwnAndLinksAreRefused) {
  TempDir dir;
  DaemonStats stats;
  const std::string open_state = dir / "open";
  fs::create_directory(open_state);
  fs::permissions(open_state, fs::perms::all);  // 0777
  try {
    Journal journal(open_state, 1s, stats);
    ADD_FAILURE() << "a 0777 state directory was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("has mode 0777"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("chmod 0750"));
  }
  const std::string linked = dir / "linked";
  fs::create_directory(linked);
  fs::permissions(linked, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
  fs::create_directory(dir / "elsewhere");
  fs::create_directory_symlink(dir / "elsewhere", linked + "/journal");
  try {
    Journal journal(linked, 1s, stats);
    ADD_FAILURE() << "a symlinked journal/ was followed";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("symlink"));
  }
  EXPECT_TRUE(fs::is_empty(dir / "elsewhere"));
}

}  // namespace
}  // namespace gyrod::daemon
