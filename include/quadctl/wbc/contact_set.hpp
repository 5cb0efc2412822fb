#pragma once
// ContactSet<Legs>: which feet are in stance and where their forces sit in
// the WBC variable
//
//   z = [ vdot (nv) | lambda_{s_0} (3) | ... | lambda_{s_{nc-1}} (3) ]   (eq. 33)
//
// with s_0 < s_1 < ... the stance legs in leg order. Swing feet have NO
// force variables (they are eliminated, not forced to zero by extra rows):
// n = nv + 3 nc changes at run time within the fixed bound nv + 3 Legs, the
// QPs are smaller when fewer feet are down (trot: 24 instead of 30), and no
// equality "lambda_swing = 0" rows have to be eliminated again by the null
// space. Everything stays fixed-size (bounded storage).
#include <array>

namespace quadctl::wbc {

/// The stance feet of one tick and their force columns in z (file comment).
template <int Legs>
struct ContactSet {
  std::array<bool, Legs> stance{};  ///< per leg: in stance (has force variables)
  std::array<int, Legs> legs{};     ///< stance legs in order, first `count` used
  std::array<int, Legs> slot{};     ///< index into legs[] of a stance leg, -1 for swing
  int count = 0;  ///< nc, number of stance legs

  ContactSet() { set(std::array<bool, Legs>{}); }
  explicit ContactSet(const std::array<bool, Legs>& s) { set(s); }  ///< From per-leg stance flags.

  /// Re-derive legs, slot and count from per-leg stance flags.
  void set(const std::array<bool, Legs>& s) {
    stance = s;
    count = 0;
    for (int l = 0; l < Legs; ++l) {
      slot[l] = s[l] ? count : -1;
      if (s[l]) legs[count++] = l;
    }
  }

  /// Number of WBC variables for a model with nv velocities.
  int numVariables(int nv) const { return nv + 3 * count; }
  /// Column of the first force component of stance leg l (slot >= 0).
  int forceColumn(int nv, int l) const { return nv + 3 * slot[l]; }
  /// Bit mask of the stance legs (a signature for warm starts).
  unsigned mask() const {
    unsigned m = 0;
    for (int l = 0; l < Legs; ++l)
      if (stance[l]) m |= 1u << l;
    return m;
  }
};

}  // namespace quadctl::wbc
