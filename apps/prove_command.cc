// `bearing-cert prove FILE`: parse, call the entry commands::Prove
// (apps/entries/entries.h), print. Also the trajectory flags `certify
// --trajectory` shares.
#include <memory>

#include "apps/commands.h"
#include "verify/trajectory.h"

namespace bearing_cert::apps {

namespace {

struct ProveArgs {
  Common c;
  commands::ProveArgs args;
};

int RunProve(const ProveArgs& a) {
  ProgressLine progress(a.c.command, ProgressLine::Wanted(a.c.quiet));
  const commands::Outcome out = commands::Prove(Loader(a.c), Options(a.c, progress), a.args);
  progress.Done();
  Print(a.c, out);
  return out.exit_code;
}

constexpr const char* kProveFooter =
    "What is proven: a validated enclosure (a tube) of the exact closed-loop trajectory of (2)/(18) under the\n"
    "file's schedule, (3) or (23), in s = ln mu from t0 to t0+T, for every start of the start set:\n"
    "  - without --radius, the one start p0 as written in the file;\n"
    "  - with --radius R, every start in the box p0 +/- R, coordinate by coordinate, of every agent\n"
    "    (leaderless) or of the followers (the leaders stay as written: they do not move).\n"
    "Claims, each verified, refuted or inconclusive on its own evidence:\n"
    "  collision_avoided  every inter-agent distance stays above gamma (refuted only when the tube proves a\n"
    "                     point of the true trajectory below gamma; inconclusive when the tube is too wide)\n"
    "  converges          p(t) reaches the target at t0+T (schedule (3): the tube enters a certified basin\n"
    "                     in which ||delta|| decays at a proven rate; under (23) refuted, as certify says)\n"
    "  input_bounded      u is bounded on [t0, t0+T) (schedule (3): b h kappa > 1, kappa the basin's proven\n"
    "                     decay rate)\n"
    "  input_c1           u is C1 (schedule (3): b h kappa > 2)\n"
    "Target: a leaderless start that misses centroid(p*) or the scale s* (every real start does) is certified\n"
    "to converge to p*' = centroid(p0) + (s0/s*)(p* - centroid(p*)), the target at the start's own centroid\n"
    "and scale (the same bearings: the leaderless law keeps both); the output says which target, p* or p*'.\n"
    "With --radius, each start of the box converges to its own p*'. Leader-follower formations converge to\n"
    "p* itself (the leaders hold it).\n"
    "Numbers: [lower, upper] are certified enclosures, printed rounded outward; 'estimate' is the\n"
    "floating-point value at the tube's centre. The paper's conditions (certify) are computed first and\n"
    "reported in one line; the trajectory certificate does not need them. --json: the keys of\n"
    "docs/schema/prove.json (claims, min_distance, peak_input, delta_at_T, basin, tube, ...).\n"
    "Exit status: 0 all four claims verified, 1 a claim refuted, 3 otherwise (inconclusive), 2 bad input.";

}  // namespace

void AddTrajectoryOptions(CLI::App* cmd, TrajectoryOptions& o, bool all) {
  cmd->add_option("--radius", o.radius,
                  "Certify every start in the box p0 +/- R, coordinate by coordinate (leaders stay as written; "
                  "default 0: the one start p0)");
  if (!all) return;
  cmd->add_option("--order", o.order, "Order of the interval Taylor step, 4 to 24 (default 12)");
  cmd->add_option("--s-max", o.s_max,
                  "Schedule (3): give up (inconclusive) when s = ln(mu) passes this without entering the basin "
                  "(default 400)");
  cmd->add_option("--basin-loss", o.basin_loss,
                  "Schedule (3): enter the basin once the certified remainder costs at most this fraction of the "
                  "linear decay rate (default 0.05; smaller: sharper rate, longer tube)");
}

std::vector<Command> RegisterProveCommands(CLI::App& app) {
  auto a = std::make_shared<ProveArgs>();  // owned by run(), as commands.h asks
  CLI::App* cmd = AddFile(app, "prove",
                          "Trajectory certificate: collision avoidance, convergence and input bounds proven by "
                          "validated integration for the file's gains and start (or a box of starts); exit 0/1/3 "
                          "= verified/refuted/inconclusive",
                          a->c);
  AddOverrides(cmd, a->c);
  AddTrajectoryOptions(cmd, a->args.options, true);
  cmd->footer(kProveFooter);
  return {Command{cmd, [a]() { return RunProve(*a); }}};
}

}  // namespace bearing_cert::apps
