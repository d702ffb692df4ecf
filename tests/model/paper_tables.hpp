// Tables 4, 6 and 8 of Son 2021, typed in from the paper once, for the section 2.2 tests and the
// exhaustive region enumeration. Counts are relative to PN1+N2; an empty set is a "-" cell (a
// pair the paper excludes as impossible).
#pragma once

#include <initializer_list>

#include "rwtacho/model/equations.hpp"

namespace rwtacho::model::test {

inline ChangeSet setOf(std::initializer_list<int> changes) {
  ChangeSet s{0};
  for (int c : changes) {
    s = s | ChangeSet::of(c);
  }
  return s;
}

inline constexpr StartRegion kStarts[] = {StartRegion::S1, StartRegion::S2, StartRegion::S3};
inline constexpr FinishRegion kFinishes[] = {FinishRegion::F1, FinishRegion::F2, FinishRegion::F3,
                                             FinishRegion::F4, FinishRegion::F5, FinishRegion::F6};

inline const char* regionName(StartRegion s) {
  return s == StartRegion::S1 ? "S1" : (s == StartRegion::S2 ? "S2" : "S3");
}
inline const char* regionName(FinishRegion f) {
  static const char* const kNames[] = {"F1", "F2", "F3", "F4", "F5", "F6"};
  return kNames[static_cast<int>(f)];
}

// Table 4: mcnt (ideal).
//        F1  F2  F3  F4  F5  F6
//   S1   0   0   0   +1  -   -
//   S2   -   0   0   +1  +1  -
//   S3   -   -   0   +1  +1  +1
inline ChangeSet paperTable4(int s, int f) {
  static const ChangeSet kNo{0};
  const ChangeSet t[3][6] = {
      {setOf({0}), setOf({0}), setOf({0}), setOf({1}), kNo, kNo},
      {kNo, setOf({0}), setOf({0}), setOf({1}), setOf({1}), kNo},
      {kNo, kNo, setOf({0}), setOf({1}), setOf({1}), setOf({1})},
  };
  return t[s][f];
}

// Table 6: mcnt (non-uniform).
//        F1        F2     F3        F4        F5     F6
//   S1   -1,0,+1   0,+1   0,+1,+2   0,+1,+2   -      -
//   S2   -         0      0,+1      0,+1      +1     -
//   S3   -         -      -1,0,+1   -1,0,+1   0,+1   0,+1,+2
inline ChangeSet paperTable6(int s, int f) {
  static const ChangeSet kNo{0};
  const ChangeSet t[3][6] = {
      {setOf({-1, 0, 1}), setOf({0, 1}), setOf({0, 1, 2}), setOf({0, 1, 2}), kNo, kNo},
      {kNo, setOf({0}), setOf({0, 1}), setOf({0, 1}), setOf({1}), kNo},
      {kNo, kNo, setOf({-1, 0, 1}), setOf({-1, 0, 1}), setOf({0, 1}), setOf({0, 1, 2})},
  };
  return t[s][f];
}

// Table 8: S-F region and phi_rem.
//   S1-F1 -1   0 <= phi_rem <= theta_e
//   S1-F3 +2   360/P - 2 theta_e <= phi_rem < 360/P
//   S1-F4 +2   360/P - theta_e <= phi_rem < 360/P
//   S3-F3 -1   0 <= phi_rem <= theta_e
//   S3-F4 -1   0 <= phi_rem <= 2 theta_e
//   S3-F6 +2   360/P - theta_e <= phi_rem < 360/P
struct Table8Row {
  StartRegion s;
  FinishRegion f;
  int anomaly;
  double loSpacings, loThetaE;  // lo = loSpacings * 360/P + loThetaE * theta_e
  double hiSpacings, hiThetaE;  // hi likewise
  double lo(double spacing, double thetaE) const { return loSpacings * spacing + loThetaE * thetaE; }
  double hi(double spacing, double thetaE) const { return hiSpacings * spacing + hiThetaE * thetaE; }
};
inline constexpr Table8Row kPaperTable8[] = {
    {StartRegion::S1, FinishRegion::F1, -1, 0, 0, 0, 1}, {StartRegion::S1, FinishRegion::F3, 2, 1, -2, 1, 0},
    {StartRegion::S1, FinishRegion::F4, 2, 1, -1, 1, 0}, {StartRegion::S3, FinishRegion::F3, -1, 0, 0, 0, 1},
    {StartRegion::S3, FinishRegion::F4, -1, 0, 0, 0, 2}, {StartRegion::S3, FinishRegion::F6, 2, 1, -1, 1, 0},
};

}  // namespace rwtacho::model::test
