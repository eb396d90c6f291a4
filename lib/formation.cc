#include "lib/formation.h"

#include <cmath>
#include <sstream>

#include "lib/errors.h"
#include "lib/internal/format.h"

namespace bearing_cert {

std::vector<int> Formation::followers() const {
  std::vector<bool> mask = leader_mask();
  std::vector<int> out;
  for (int i = 0; i < n(); ++i)
    if (!mask[i]) out.push_back(i);
  return out;
}

std::vector<bool> Formation::leader_mask() const {
  std::vector<bool> mask(n(), false);
  for (int l : leaders) mask[l] = true;
  return mask;
}

std::vector<int> Formation::follower_coordinates() const {
  std::vector<int> out;
  for (int i : followers())
    for (int k = 0; k < d; ++k) out.push_back(i * d + k);
  return out;
}

namespace {

void CheckPositive(const char* key, const std::optional<double>& v) {
  if (!v) return;
  if (!std::isfinite(*v) || !(*v > 0))
    throw InputError(std::string(key) + " = " + internal::Num(*v) + ": must be a finite number > 0");
}

}  // namespace

void ValidateGains(const GainSpec& g, const std::optional<double>& gamma) {
  CheckPositive("gains.a", g.a);
  CheckPositive("gains.b", g.b);
  CheckPositive("gains.h", g.h);
  CheckPositive("gains.T", g.T);
  CheckPositive("gains.T_bar", g.T_bar);
  CheckPositive("gamma", gamma);
  if (g.T_bar && g.T && !(*g.T_bar > *g.T))
    throw InputError("gains.T_bar = " + internal::Num(*g.T_bar) +
                     ": must be greater than gains.T = " + internal::Num(*g.T));
}

void ApplyOverrides(const Overrides& o, Formation* f) {
  if (o.gains.a) f->gains.a = o.gains.a;
  if (o.gains.b) f->gains.b = o.gains.b;
  if (o.gains.h) f->gains.h = o.gains.h;
  if (o.gains.T) f->gains.T = o.gains.T;
  if (o.gains.T_bar) f->gains.T_bar = o.gains.T_bar;
  if (o.gamma) f->gamma = o.gamma;
  ValidateGains(f->gains, f->gamma);
}

Gains ResolveGains(const Formation& f) {
  auto need = [](const std::optional<double>& v, const char* key, const char* flag) {
    if (!v)
      throw InputError(std::string("gains.") + key +
                       " is missing: give it in the file's "
                       "\"gains\" object or with " +
                       flag);
    return *v;
  };
  Gains g;
  g.a = need(f.gains.a, "a", "--a");
  g.b = need(f.gains.b, "b", "--b");
  g.h = need(f.gains.h, "h", "--h");
  g.T = need(f.gains.T, "T", "--T");
  g.T_bar = f.gains.T_bar;
  ValidateGains(f.gains, f.gamma);
  return g;
}

const VecX& RequireInitial(const Formation& f) {
  if (!f.initial)
    throw InputError(
        "initial is missing: this command needs the initial positions p(t0), "
        "n rows of d numbers");
  return *f.initial;
}

double RequireGamma(const Formation& f) {
  if (!f.gamma) throw InputError("gamma is missing: give the collision radius in the file or with --gamma");
  return *f.gamma;
}

}  // namespace bearing_cert
