#pragma once
// Numbers in error messages and notes: enough digits to recognise the input.

#include <cstdio>
#include <string>

namespace gyrod::core::north {

[[nodiscard]] inline std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", x);
  return text;
}

}  // namespace gyrod::core::north
