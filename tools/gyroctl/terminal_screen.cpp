#include "tools/gyroctl/terminal_screen.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <sys/ioctl.h>
#include <unistd.h>

namespace gyrod::tools::gyroctl {

TerminalScreen::TerminalScreen(int fd) : fd_(fd) {
  write_all("\x1b[?25l");  // hide the cursor
}

TerminalScreen::~TerminalScreen() {
  write_all("\x1b[0m\x1b[?25h");  // colours off, cursor back
}

int TerminalScreen::width() const {
  winsize size{};
  if (::ioctl(fd_, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  return 80;
}

int TerminalScreen::height() const {
  winsize size{};
  if (::ioctl(fd_, TIOCGWINSZ, &size) == 0 && size.ws_row > 0) return size.ws_row;
  return 24;
}

void TerminalScreen::draw(const std::vector<std::string>& lines) {
  std::string out;
  if (drawn_ > 0) out += "\x1b[" + std::to_string(drawn_) + "F";  // to the first line of the last drawing
  out += "\x1b[J";                                                // clear from there down
  const auto shown = std::min<std::size_t>(lines.size(), static_cast<std::size_t>(std::max(1, height() - 1)));
  for (std::size_t i = 0; i < shown; ++i) out += lines[i] + "\x1b[0m\n";
  write_all(out);
  drawn_ = static_cast<int>(shown);
}

void TerminalScreen::print_below(const std::string& text) {
  write_all(text);
  drawn_ = 0;
}

bool TerminalScreen::colour_wanted(int fd) {
  if (::isatty(fd) == 0) return false;
  if (const char* no = std::getenv("NO_COLOR"); no != nullptr && *no != '\0') return false;
  const char* term = std::getenv("TERM");
  return term == nullptr || std::strcmp(term, "dumb") != 0;
}

void TerminalScreen::write_all(const std::string& text) const {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the terminal went away: nothing to tell it
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace gyrod::tools::gyroctl
