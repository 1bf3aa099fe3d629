#pragma once
// A systematic error of the readings that depends on where the pointer is, not when: the
// scale map's uncertainty as a field over the reading u (docs/fitter.md, "The systematic
// part"). Each mode m is one independent 1-sigma pattern e_m(u) of the readings' error
// (the map's parameter covariance C = L L^T pushed through the map: e_m(u) = d u/d p . L_m);
// the fit takes each pattern through its own normal equations, db_m = (C_fit J^T W e_m)_b,
// and sigma_b's systematic part is sqrt(sum_m db_m^2). A constant pattern gives db = e
// (the map's sigma at the mean); a pure scale error (e proportional to u - b) is taken up
// by the amplitude and gives none; what is left, the pattern's curvature over the swing,
// enters b with the fit's own leverage, which is large while less than a period is seen.
//
// Tabulated on a uniform grid (linear interpolation, constant beyond the ends), in
// fixed-size storage: copying and evaluating it allocate nothing.

#include <array>
#include <span>

namespace gyrod::core::fit {

class SystematicField {
 public:
  static constexpr int kMaxModes = 8;
  static constexpr int kMaxNodes = 64;

  SystematicField() = default;
  /// A field of `modes` patterns on the grid u_begin + k step, k < nodes (all zero).
  /// Throws InputError unless 1 <= modes <= kMaxModes, 2 <= nodes <= kMaxNodes and step > 0.
  SystematicField(double u_begin_incr, double step_incr, int nodes, int modes);

  void set_value(int mode, int node, double value_incr);
  [[nodiscard]] bool empty() const { return modes_ == 0; }
  [[nodiscard]] int modes() const { return modes_; }
  [[nodiscard]] int nodes() const { return nodes_; }
  [[nodiscard]] double node_incr(int node) const { return u_begin_incr_ + step_incr_ * node; }
  /// Every mode's value at u into out[0 .. modes()).
  void values(double u_incr, std::span<double, kMaxModes> out) const;

 private:
  double u_begin_incr_ = 0.0;
  double step_incr_ = 1.0;
  int nodes_ = 0;
  int modes_ = 0;
  std::array<double, static_cast<std::size_t>(kMaxModes) * kMaxNodes> values_{};
};

}  // namespace gyrod::core::fit
