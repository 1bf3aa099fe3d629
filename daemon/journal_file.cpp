#include "daemon/journal_file.hpp"

#include <cerrno>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gyrod::daemon {

JournalFile::JournalFile(capture::UniqueFd fd, std::uint64_t committed, const JournalFileSystem& io)
    : fd_(std::move(fd)), committed_(committed), backlog_(1 << 16), io_(&io) {}

std::optional<JournalFile> JournalFile::create(int directory, const std::string& name, const JournalFileSystem& io) {
  JournalFile file(capture::UniqueFd(), 0, io);
  file.directory_ = directory;
  file.name_ = name;
  const int error = file.create_now();
  if (error != 0 && error != ENOSPC && error != EDQUOT) {
    errno = error;
    return std::nullopt;
  }
  return file;
}

int JournalFile::create_now() {
  capture::UniqueFd fd(io_->create(directory_, name_.c_str()));
  if (!fd) return errno;
  // Held while the measurement runs: a recovery (another gyrod start) leaves it alone.
  (void)::flock(fd.get(), LOCK_EX | LOCK_NB);
  fd_ = std::move(fd);
  return 0;
}

std::optional<JournalFile> JournalFile::open_existing(int directory, const std::string& name,
                                                      const JournalFileSystem& io) {
  capture::UniqueFd fd(::openat(directory, name.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC));
  if (!fd) return std::nullopt;
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) return std::nullopt;
  if (!S_ISREG(st.st_mode)) {
    errno = EINVAL;
    return std::nullopt;
  }
  return JournalFile(std::move(fd), static_cast<std::uint64_t>(st.st_size), io);
}

int JournalFile::flush() {
  if (!fd_) {
    if (const int error = create_now(); error != 0) return error;
  }
  const std::string_view data = backlog_.view();
  std::size_t written = 0;
  while (written < data.size()) {
    const ssize_t n =
        io_->pwrite(fd_.get(), data.data() + written, data.size() - written, static_cast<off_t>(committed_ + written));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      // Whatever part of the backlog reached the file goes again: the file ends at its
      // last complete record (if even the cut fails, the next flush overwrites the part).
      if (written > 0) (void)::ftruncate(fd_.get(), static_cast<off_t>(committed_));
      return error;
    }
    written += static_cast<std::size_t>(n);
  }
  committed_ += data.size();
  backlog_.clear();
  return 0;
}

int JournalFile::sync() {
  if (!fd_) return 0;  // nothing written yet
  return io_->fdatasync(fd_.get()) == 0 ? 0 : errno;
}

}  // namespace gyrod::daemon
