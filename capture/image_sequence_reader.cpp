#include "capture/image_sequence_reader.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>

#include "capture/image_sequence_format.hpp"
#include "core/error.hpp"

namespace gyrod::capture::image_sequence {

namespace fs = std::filesystem;

namespace {

// The frame number in a name like "000123.png"; -1 if the stem is not all digits.
std::int64_t number_in_name(const std::string& file) {
  const std::string stem = fs::path(file).stem().string();
  if (stem.empty() || stem.size() > 15) return -1;
  std::int64_t n = 0;
  for (const char c : stem) {
    if (std::isdigit(static_cast<unsigned char>(c)) == 0) return -1;
    n = n * 10 + (c - '0');
  }
  return n;
}

}  // namespace

Reader::Reader(fs::path directory) : directory_(std::move(directory)) {
  const fs::path csv = directory_ / kFramesFile;
  std::ifstream in(csv);
  if (!in) {
    throw InputError(csv.string() + " cannot be read: an image-sequence directory needs a frames.csv (header \"" +
                     std::string(kFramesHeader) + "\"; see docs/image-sequence.md)");
  }
  std::string line;
  std::size_t line_number = 0;
  auto fail = [&](const std::string& why) {
    throw InputError(csv.string() + " line " + std::to_string(line_number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1) {
      if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 BOM from a spreadsheet
      if (line != kFramesHeader) fail("the header must be exactly \"" + std::string(kFramesHeader) + "\"");
      continue;
    }
    if (line.empty()) continue;
    const auto comma = line.rfind(',');
    if (comma == std::string::npos || comma == 0) fail("expected file,t");
    Entry e;
    e.file = line.substr(0, comma);
    const char* first = line.data() + comma + 1;
    const char* last = line.data() + line.size();
    const auto [p, ec] = std::from_chars(first, last, e.t_s);
    if (ec != std::errc() || p != last || !std::isfinite(e.t_s)) fail("t must be a decimal number of seconds");
    if (std::abs(e.t_s) > kMaxAbsTime_s) {
      fail("t = " + line.substr(comma + 1) + " is not a time gyrod takes (|t| at most 9e9 s)");
    }
    if (!entries_.empty() && !(e.t_s > entries_.back().t_s)) {
      fail("times must increase (t = " + line.substr(comma + 1) + " after " + std::to_string(entries_.back().t_s) +
           ")");
    }
    entries_.push_back(std::move(e));
  }
  if (entries_.empty()) {
    throw InputError(csv.string() + " lists no frames");
  }
  // gyrosim names files by frame number, so lost frames leave gaps in the names: keep
  // them as sequence gaps when every name is a number and the numbers increase.
  numbered_by_file_name_ = true;
  std::int64_t previous = -1;
  for (const auto& e : entries_) {
    const std::int64_t n = number_in_name(e.file);
    if (n <= previous) {
      numbered_by_file_name_ = false;
      break;
    }
    previous = n;
  }
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    entries_[i].sequence = numbered_by_file_name_ ? number_in_name(entries_[i].file) : static_cast<std::int64_t>(i);
  }
}

void Reader::read(std::size_t index, cv::Mat& grey) {
  images_.read(directory_ / entries_.at(index).file, grey, limits_);
}

}  // namespace gyrod::capture::image_sequence
