#include "daemon/journal_part.hpp"

#include <cerrno>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "capture/unique_fd.hpp"
#include "core/error.hpp"

namespace gyrod::daemon {

JournalPart read_journal_part(const std::string& path, std::uint64_t offset, std::size_t max_bytes) {
  capture::UniqueFd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (!fd) throw SystemError("cannot open " + path, errno);
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw SystemError("cannot stat " + path, errno);
  JournalPart part;
  part.offset = offset;
  part.size = static_cast<std::uint64_t>(st.st_size);
  part.next_offset = offset;
  if (offset >= part.size || max_bytes == 0) return part;
  const std::size_t wanted = static_cast<std::size_t>(std::min<std::uint64_t>(max_bytes, part.size - offset));
  part.data.resize(wanted);
  std::size_t got = 0;
  while (got < wanted) {
    const ssize_t n = ::pread(fd.get(), part.data.data() + got, wanted - got, static_cast<off_t>(offset + got));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw SystemError("cannot read " + path, errno);
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  part.data.resize(got);
  // Whole lines only: a line still being written (or longer than the part) waits.
  const auto last_newline = part.data.rfind('\n');
  if (last_newline == std::string::npos) {
    if (got < max_bytes) part.data.clear();  // a torn last line: nothing complete yet
  } else {
    part.data.resize(last_newline + 1);
  }
  part.next_offset = offset + part.data.size();
  return part;
}

}  // namespace gyrod::daemon
