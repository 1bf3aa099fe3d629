#include "daemon/journal_file.hpp"

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace gyrod::daemon {

JournalFile::JournalFile(capture::UniqueFd fd, std::uint64_t committed, const JournalFileSystem& io)
    : fd_(std::move(fd)), committed_(committed), backlog_(1 << 16), io_(&io) {}

std::optional<JournalFile> JournalFile::create(int directory, const std::string& name, const JournalFileSystem& io) {
  capture::UniqueFd fd(::openat(directory, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0640));
  if (!fd) return std::nullopt;
  return JournalFile(std::move(fd), 0, io);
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
  return io_->fdatasync(fd_.get()) == 0 ? 0 : errno;
}

}  // namespace gyrod::daemon
