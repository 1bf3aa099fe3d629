#include "capture/grey_image_file.hpp"

#include <cerrno>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "capture/media_module.hpp"
#include "capture/unique_fd.hpp"
#include "codec/image_kind.hpp"
#include "codec/png_codec.hpp"
#include "codec/pnm_codec.hpp"
#include "core/error.hpp"

namespace gyrod::capture {

namespace {

void read_whole_file(const std::filesystem::path& path, std::vector<std::uint8_t>& bytes) {
  // O_NONBLOCK: a FIFO must not hang the open; regular files ignore it.
  const UniqueFd fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (!fd) throw InputError(path.string() + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw InputError(path.string() + ": cannot stat (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) throw InputError(path.string() + ": not a regular file (a device, a FIFO?): not an image");
  if (static_cast<std::uint64_t>(st.st_size) > kMaxImageFileBytes) {
    throw InputError(path.string() + ": " + std::to_string(st.st_size >> 20) +
                     " MiB, larger than an image file gyrod reads (" + std::to_string(kMaxImageFileBytes >> 20) +
                     " MiB)");
  }
  bytes.clear();
  std::size_t size = 0;
  while (true) {
    if (size >= kMaxImageFileBytes) throw InputError(path.string() + ": grows while it is read: not an image");
    if (bytes.size() < size + 65536) bytes.resize(size + 65536);
    const ssize_t n = ::read(fd.get(), bytes.data() + size, bytes.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path.string() + ": cannot read (" + std::strerror(errno) + ")");
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  bytes.resize(size);
}

}  // namespace

void GreyImageFileReader::read(const std::filesystem::path& path, cv::Mat& grey, const codec::ImageLimits& limits) {
  read_whole_file(path, bytes_);
  try {
    switch (codec::image_kind(bytes_)) {
      case codec::ImageKind::png:
        codec::decode_png_grey(bytes_, grey, scratch_, limits);
        return;
      case codec::ImageKind::jpeg:
        jpeg_.decode_grey(bytes_, grey, limits);
        return;
      case codec::ImageKind::pnm:
        codec::decode_pnm_grey(bytes_, grey, scratch_, limits);
        return;
      case codec::ImageKind::other:
        break;
    }
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  if (bytes_.empty()) throw InputError(path.string() + ": empty file, not an image");
  std::string why;
  if (!media_module().read_grey_image(path.string(), grey, why)) {
    throw InputError(path.string() + ": not PNG, JPEG or PGM, and OpenCV cannot read it either (" + why + ")");
  }
  // OpenCV checked the size against the cap before decoding (media_module.cpp sets its
  // limits); the expected size can only be checked now.
  try {
    codec::check_image_size(static_cast<std::uint32_t>(grey.cols), static_cast<std::uint32_t>(grey.rows), limits);
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

void GreyImageFileWriter::write(const std::filesystem::path& path, const cv::Mat& grey,
                                image_sequence::ImageFormat format, int jpeg_quality) {
  std::span<const std::uint8_t> bytes;
  switch (format) {
    case image_sequence::ImageFormat::png:
      codec::encode_png_grey(grey, encoded_);
      bytes = encoded_;
      break;
    case image_sequence::ImageFormat::jpeg:
      bytes = jpeg_.encode_grey(grey, jpeg_quality);
      break;
    case image_sequence::ImageFormat::pgm:
      codec::encode_pgm(grey, encoded_);
      bytes = encoded_;
      break;
  }
  UniqueFd fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (!fd) throw SystemError("cannot create " + path.string() + ": " + std::strerror(errno), errno);
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd.get(), bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw SystemError("cannot write " + path.string() + ": " + std::strerror(errno), errno);
    written += static_cast<std::size_t>(n);
  }
  // close() is where some file systems (NFS, FUSE) report a failed write.
  if (::close(fd.release()) != 0)
    throw SystemError("cannot write " + path.string() + ": " + std::strerror(errno), errno);
}

}  // namespace gyrod::capture
