#pragma once
// Bad input must be an InputError whose message names the fields at fault.

#include <initializer_list>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "core/north/north_solver.hpp"

namespace gyrod::core::north::testing {

inline void expect_input_error(const NorthInputs& inputs, std::initializer_list<std::string> words) {
  try {
    (void)solve_north(inputs, {.samples = 0, .seed = 1});
    ADD_FAILURE() << "accepted bad input; expected an error naming " << *words.begin();
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& w : words) EXPECT_NE(message.find(w), std::string::npos) << "'" << w << "' not in: " << message;
  }
}

}  // namespace gyrod::core::north::testing
