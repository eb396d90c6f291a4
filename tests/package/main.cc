// Uses the installed library: exact rigidity of a triangle (rigid in the plane).
#include "lib/formation.h"
#include "verify/exact_rigidity.h"

int main() {
  bearing_cert::Formation f;
  f.d = 2;
  f.target.resize(6);
  f.target << 0, 0, 1, 0, 0, 1;
  f.edges = {{0, 1}, {1, 2}, {0, 2}};
  return bearing_cert::CertifyRigidity(f).verdict == bearing_cert::Verdict::kVerified ? 0 : 1;
}
