#pragma once
// One journal file written in whole records or not at all. Records are serialised into
// the file's backlog (memory); flush() writes the backlog with pwrite(2) at the end of
// what is known to be complete, checks that every byte went out and, if not (disk
// full, I/O error), cuts the file back to its last complete record and keeps the
// backlog for the next attempt. So a full disk never tears a line: the file ends with
// a complete record, the records not yet written wait in memory, and the next flush
// after space returns writes them where they belong.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <fcntl.h>
#include <sys/types.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "daemon/json_writer.hpp"

namespace gyrod::daemon {

/// The system calls a journal file makes; tests replace them (a disk that fills up).
struct JournalFileSystem {
  std::function<ssize_t(int fd, const void* data, std::size_t size, off_t offset)> pwrite = ::pwrite;
  std::function<int(int fd)> fdatasync = ::fdatasync;
  /// Creates `name` in `directory` exclusively (O_EXCL, O_NOFOLLOW, 0640): an fd or -1.
  std::function<int(int directory, const char* name)> create = [](int directory, const char* name) {
    return ::openat(directory, name, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0640);
  };
};

class JournalFile {
 public:
  /// Creates `name` in the directory `directory` (an fd that outlives the file;
  /// O_EXCL, O_NOFOLLOW, 0640) and locks it (flock: a recovery leaves it alone). On a
  /// full disk the file is created by the first flush() that succeeds; empty with
  /// errno set for any other failure.
  static std::optional<JournalFile> create(int directory, const std::string& name, const JournalFileSystem& io);
  /// Opens an existing regular file to append to (a finished measurement's META).
  static std::optional<JournalFile> open_existing(int directory, const std::string& name, const JournalFileSystem& io);

  /// False until the file exists (a disk that was full when it was to be created).
  [[nodiscard]] bool created() const { return fd_.valid(); }
  /// Where the next record goes: serialise whole records (end_line()) into it.
  [[nodiscard]] JsonWriter& backlog() { return backlog_; }
  [[nodiscard]] std::size_t backlog_bytes() const { return backlog_.size(); }
  /// Bytes of complete records in the file.
  [[nodiscard]] std::uint64_t committed_bytes() const { return committed_; }

  /// Writes the backlog (creating the file first if it does not exist yet). 0 on
  /// success (the backlog is empty then), else the errno; the file then ends at its
  /// last complete record and the backlog is kept.
  int flush();
  /// fdatasync; 0 or the errno.
  int sync();

 private:
  JournalFile(capture::UniqueFd fd, std::uint64_t committed, const JournalFileSystem& io);
  /// Creates and locks the file; 0 or the errno.
  int create_now();

  int directory_ = -1;
  std::string name_;
  capture::UniqueFd fd_;
  std::uint64_t committed_ = 0;
  JsonWriter backlog_;
  const JournalFileSystem* io_;
};

}  // namespace gyrod::daemon
