// `bearing-cert hardware FILE --profile PROFILE`: parse, call
// analysis::RunHardware, print; --out writes the ROS 2 parameters file.
#include <unistd.h>

#include <cctype>
#include <iostream>
#include <memory>

#include "analysis/hardware.h"
#include "apps/commands.h"
#include "lib/errors.h"
#include "lib/robot_profile.h"
#include "lib/safe_output.h"
#include "reports/hardware_render.h"

namespace bearing_cert::apps {

namespace an = bearing_cert::analysis;

namespace {

struct HardwareArgs {
  Common c;
  std::string profile;
  std::string out;
  std::string node_name = "bearing_formation_controller";
  bool force = false;
  int runs = an::ValidationOptions{}.runs;
  std::uint64_t seed = 1;
  int threads = 0;
  bool no_validate = false;
};

bool ValidNodeName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}

int RunHardwareCommand(const HardwareArgs& a) {
  if (!a.out.empty()) {
    if (a.out.size() < 5 || (a.out.substr(a.out.size() - 5) != ".yaml" && a.out.substr(a.out.size() - 4) != ".yml"))
      throw InputError("--out " + a.out + ": the ROS 2 parameters file must end in .yaml or .yml");
    if (!a.force && access(a.out.c_str(), F_OK) == 0)
      throw InputError("--out " + a.out + ": exists; give --force to replace it");
  }
  if (!ValidNodeName(a.node_name))
    throw InputError("--node-name " + a.node_name +
                     ": must be a ROS 2 node name (letters, digits, _; not starting with a digit)");
  const ProfileSource ps = LoadRobotProfile(a.profile);
  // The profile's T is the deployment's; gains are chosen unless all of --a --b --h --T-bar are given.
  Common c = a.c;
  c.overrides.gains.T = ps.profile.T;
  const GainSpec& given = a.c.overrides.gains;
  const int n_given = given.a.has_value() + given.b.has_value() + given.h.has_value() + given.T_bar.has_value();
  if (n_given != 0 && n_given != 4)
    throw InputError(
        "hardware: give all of --a --b --h --T-bar to certify fixed gains, or none to let the search choose them");
  if (a.c.overrides.gains.T) throw InputError("hardware: --T is not an option here: T comes from the profile (\"T\")");
  // The file's gains are not used (it may have none, or another T): the search or the flags give them.
  Problem p = ResolveProblem(LoadSource(c.file), Overrides{GainSpec{}, c.overrides.gamma}, Needs::kTarget);
  c.input_sha256 = p.source.sha256;
  an::HardwareOptions o;
  o.spectrum = SpectrumOpts(c);
  if (n_given == 4) {
    Gains g;
    g.a = *given.a;
    g.b = *given.b;
    g.h = *given.h;
    g.T = ps.profile.T;
    g.T_bar = *given.T_bar;
    ValidateGains(GainSpec{g.a, g.b, g.h, g.T, g.T_bar}, std::nullopt);
    o.fixed = g;
  }
  o.validate = !a.no_validate;
  o.validation.runs = a.runs;
  o.validation.seed = a.seed;
  o.validation.threads = a.threads;
  ProgressLine progress(c.command, ProgressLine::Wanted(c.quiet));
  o.progress = progress.PhaseCallback();
  const an::HardwareResult r = an::RunHardware(p, ps.profile, o);
  progress.Done();
  nlohmann::json j = HardwareJson(p.formation(), ps, r);
  std::string text = HardwareText(p.formation(), ps, r);
  if (!a.out.empty()) {
    const std::string yaml = Ros2ParamsYaml(r, ps.profile, a.node_name, j["certificate_sha256"].get<std::string>(),
                                            p.source.sha256, ps.sha256);
    WriteRules rules;
    rules.inputs = {c.file, a.profile};
    rules.context = "--out ";
    WriteFileAtomically(a.out, yaml, rules);
    j["ros2_params"] = a.out;
    text += "ROS 2 parameters: " + a.out + " (node " + a.node_name + "; load with --params-file)\n";
  }
  Print(c, j, text);
  return r.ExitCode();
}

}  // namespace

std::vector<Command> RegisterHardwareCommands(CLI::App& app) {
  // Shared with the run() callback, which keeps it alive while CLI11 parses into it.
  auto a = std::make_shared<HardwareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "hardware",
      "Gains for a robot profile, every requirement certified (theorem, wheel speed, sampling, final error, noise), "
      "validated on simulated robots; exit 0/1/3 as certify");
  AddFile(cmd, a->c);
  cmd->add_option("--profile", a->profile,
                  "Robot profile (JSON: model, limits, control_rate, bearing_noise, latency, T; see README)")
      ->required();
  auto opt = [&](const char* name, std::optional<double>* dst, const char* help) {
    cmd->add_option_function<double>(
        name, [dst](const double& v) { *dst = v; }, help);
  };
  opt("--a", &a->c.overrides.gains.a, "Certify this a (with --b --h --T-bar) instead of searching");
  opt("--b", &a->c.overrides.gains.b, "Certify this b (with --a --h --T-bar)");
  opt("--h", &a->c.overrides.gains.h, "Certify this h (with --a --b --T-bar)");
  opt("--T-bar", &a->c.overrides.gains.T_bar, "Certify this T_bar > T (with --a --b --h)");
  opt("--T", &a->c.overrides.gains.T, "Not accepted: T is the profile's");
  opt("--gamma", &a->c.overrides.gamma, "Collision radius gamma > 0 of (7) (overrides gamma)");
  cmd->add_option("--out", a->out, "Write the ROS 2 parameters file (FILE.yaml, atomically)");
  cmd->add_option("--node-name", a->node_name,
                  "Node name in the parameters file (default bearing_formation_controller)");
  cmd->add_flag("--force", a->force, "Replace an existing --out file");
  cmd->add_option("--runs", a->runs, "Validation runs (default 64)");
  cmd->add_option("--seed", a->seed, "Validation seed (default 1); the same seed gives the same runs");
  cmd->add_option("--threads", a->threads, "Validation threads (0 = all cores); results do not depend on it");
  cmd->add_flag("--no-validate", a->no_validate, "Skip the validation Monte Carlo");
  return {Command{cmd, [a]() { return RunHardwareCommand(*a); }}};
}

}  // namespace bearing_cert::apps
