#pragma once
// A measured or known quantity: its value and its standard deviation (1 sigma), in
// the unit its name carries.

namespace gyrod::core::north {

struct Quantity {
  double value = 0.0;
  double sigma = 0.0;
};

}  // namespace gyrod::core::north
