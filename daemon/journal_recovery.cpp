#include "daemon/journal_recovery.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "core/error.hpp"
#include "daemon/journal_format.hpp"
#include "daemon/journal_reader.hpp"
#include "daemon/json_writer.hpp"
#include "daemon/log.hpp"
#include "daemon/record_serializer.hpp"
#include "daemon/utc_time.hpp"
#include "daemon/write_all.hpp"

namespace gyrod::daemon {

namespace {

namespace fs = std::filesystem;

// True if bytes [from, to) of the file hold a newline: more than one torn line.
bool has_newline_after(int fd, std::uint64_t from, std::uint64_t to) {
  std::string tail(to - from, '\0');
  const ssize_t n = ::pread(fd, tail.data(), tail.size(), static_cast<off_t>(from));
  return n > 0 && tail.substr(0, static_cast<std::size_t>(n) - 1).find('\n') != std::string::npos;
}

// Completes an interrupted journal file; returns its summary.
SummaryRecord complete(int fd, const std::string& path, const JournalContents& c, RecoveredMeasurement& report) {
  report.id = c.info->id;
  report.samples = c.samples;
  report.discarded_bytes = c.file_bytes - c.valid_bytes;
  if (c.last_sample) report.last_t_s = c.last_sample->t_s;
  if (report.discarded_bytes > 0) {
    // A crash tears only the last line. More than that is damage of another kind:
    // keep the original before cutting, so nothing is destroyed by the recovery.
    if (has_newline_after(fd, c.valid_bytes, c.file_bytes)) {
      report.damaged_copy = path + ".damaged";
      std::error_code ec;
      fs::copy_file(path, report.damaged_copy, fs::copy_options::overwrite_existing, ec);
      if (ec) throw SystemError("keeping a copy of damaged journal " + path, ec.value());
    }
    if (::ftruncate(fd, static_cast<off_t>(c.valid_bytes)) != 0) {
      throw SystemError("cutting the torn tail off " + path, errno);
    }
  }
  SummaryRecord s;
  s.info = *c.info;
  s.ended_utc = utc_iso8601(std::chrono::system_clock::now());
  s.end = EndReason::recovered;
  s.frames = c.samples;
  if (c.first_sample && c.last_sample) {
    s.t_s = c.last_sample->t_s;
    s.frames_lost = std::max<std::int64_t>(0, c.last_sample->seq - c.first_sample->seq + 1 - c.samples);
  }
  if (c.last_fit) {
    s.fit = *c.last_fit;
  } else {
    s.fit.state = FitState::acquiring;
  }
  JsonWriter w(2048);
  w.begin_object();
  w.field("class", "RECOVERED");
  w.field("at", s.ended_utc);
  w.field("samples", c.samples);
  if (c.last_sample) w.field("last_seq", c.last_sample->seq);
  w.field("discarded_bytes", static_cast<std::int64_t>(report.discarded_bytes));
  w.end_object();
  w.end_line();
  write_summary(w, s);
  if (::lseek(fd, 0, SEEK_END) < 0 || !write_all(fd, w.view()) || ::fdatasync(fd) != 0) {
    throw SystemError("completing " + path, errno);
  }
  return s;
}

}  // namespace

JournalScan scan_and_recover(const std::string& journal_directory) {
  JournalScan scan;
  std::error_code ec;
  if (!fs::exists(journal_directory, ec)) return scan;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(journal_directory, ec)) {
    if (entry.path().extension() != journal::kExtension) continue;
    std::error_code status_error;
    if (entry.symlink_status(status_error).type() != fs::file_type::regular) {
      log::warning("journal: %s is not a regular file (a symlink?); left alone", entry.path().c_str());
      continue;
    }
    files.push_back(entry.path());
  }
  if (ec) throw SystemError("listing " + journal_directory, ec.value());
  std::sort(files.begin(), files.end());  // names start with the UTC start time

  for (const auto& file : files) {
    const std::string path = file.string();
    capture::UniqueFd fd(::open(path.c_str(), O_RDWR | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC));
    if (!fd) {
      log::warning("journal: cannot open %s: %s", path.c_str(), std::strerror(errno));
      continue;
    }
    struct stat st {};
    if (::fstat(fd.get(), &st) != 0 || !S_ISREG(st.st_mode)) {
      log::warning("journal: %s is not a regular file; left alone", path.c_str());
      continue;
    }
    if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) {
      log::info("journal: %s is being written by another gyrod; left alone", path.c_str());
      continue;
    }
    JournalContents c;
    try {
      c = read_journal_file(path);
    } catch (const SystemError& e) {
      log::warning("journal: %s", e.what());
      continue;
    }
    if (!c.info) {
      const std::string aside = path + ".unreadable";
      log::warning("journal: %s has no readable header (%llu bytes); moved to %s", path.c_str(),
                   static_cast<unsigned long long>(c.file_bytes), aside.c_str());
      ::rename(path.c_str(), aside.c_str());
      scan.unreadable.push_back(aside);
      continue;
    }
    scan.annotations[std::string(c.info->id.view())] = c.annotations;
    if (c.damaged_lines > 0) {
      log::warning("journal: %s has %lld damaged line(s) before its last record; they were skipped", path.c_str(),
                   static_cast<long long>(c.damaged_lines));
    }
    if (c.summary) {
      // Complete. A torn tail after it (an annotation cut by a crash) is cut off, so the
      // next record appended starts on a line of its own.
      if (c.file_bytes > c.valid_bytes && !has_newline_after(fd.get(), c.valid_bytes, c.file_bytes) &&
          ::ftruncate(fd.get(), static_cast<off_t>(c.valid_bytes)) != 0) {
        log::warning("journal: cannot cut the torn tail off %s: %s", path.c_str(), std::strerror(errno));
      }
      scan.results.push_back(*c.summary);
      continue;
    }
    RecoveredMeasurement report;
    try {
      scan.results.push_back(complete(fd.get(), path, c, report));
    } catch (const SystemError& e) {
      log::error("journal: %s: %s", e.what(), std::strerror(e.error_number()));
      continue;
    }
    log::notice("journal: recovered measurement %.*s (%s): %lld samples up to t = %.3f s%s",
                static_cast<int>(report.id.view().size()), report.id.view().data(),
                std::string(core::fit::to_string(c.info->kind)).c_str(), static_cast<long long>(report.samples),
                report.last_t_s.value_or(0.0), report.discarded_bytes > 0 ? "; a torn last record was cut off" : "");
    if (!report.damaged_copy.empty()) {
      log::warning(
          "journal: %s was damaged before its end (%llu bytes after the damage were not used); the original "
          "is kept as %s",
          path.c_str(), static_cast<unsigned long long>(report.discarded_bytes), report.damaged_copy.c_str());
    }
    scan.recovered.push_back(report);
  }
  return scan;
}

}  // namespace gyrod::daemon
