#pragma once
// A file mode as ls and chmod spell it ("0750"), for messages about permissions.

#include <cstdio>
#include <string>

namespace gyrod::daemon {

[[nodiscard]] inline std::string octal_mode(unsigned mode) {
  char text[8];
  std::snprintf(text, sizeof text, "%04o", mode & 07777u);
  return text;
}

}  // namespace gyrod::daemon
