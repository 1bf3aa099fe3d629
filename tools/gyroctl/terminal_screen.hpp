#pragma once
// Redraws a block of lines in place on a terminal with plain ANSI escapes (cursor up,
// clear to the end of the screen): no curses needed for one block that changes a few
// times a second. Hides the cursor while it lives and leaves the last drawing on the
// screen, cursor below it, when it goes.

#include <string>
#include <vector>

namespace gyrod::tools::gyroctl {

class TerminalScreen {
 public:
  explicit TerminalScreen(int fd);
  ~TerminalScreen();
  TerminalScreen(const TerminalScreen&) = delete;
  TerminalScreen& operator=(const TerminalScreen&) = delete;

  /// The terminal's size now (80x24 if it does not say).
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  /// Replaces the previous drawing with `lines` (at most height() - 1 of them are shown).
  void draw(const std::vector<std::string>& lines);
  /// Writes `text` below the drawing; the next draw() starts below it.
  void print_below(const std::string& text);

  /// Whether to use colour: a terminal, TERM not "dumb", NO_COLOR not set.
  [[nodiscard]] static bool colour_wanted(int fd);

 private:
  void write_all(const std::string& text) const;

  int fd_;
  int drawn_ = 0;
};

}  // namespace gyrod::tools::gyroctl
