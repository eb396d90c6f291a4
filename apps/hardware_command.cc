// `bearing-cert hardware FILE --profile PROFILE`: parse, call the entry
// commands::Hardware (apps/entries/entries.h), print; --out writes the ROS 2
// parameters file.
#include <unistd.h>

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
  commands::HardwareArgs args;
  std::string profile;
  std::string out;
  bool force = false;
  bool no_validate = false;
  bool no_trajectory = false;
};

int RunHardwareCommand(const HardwareArgs& a) {
  if (!a.out.empty()) {
    if (a.out.size() < 5 || (a.out.substr(a.out.size() - 5) != ".yaml" && a.out.substr(a.out.size() - 4) != ".yml"))
      throw InputError("--out " + a.out + ": the ROS 2 parameters file must end in .yaml or .yml");
    if (!a.force && access(a.out.c_str(), F_OK) == 0)
      throw InputError("--out " + a.out + ": exists; give --force to replace it");
  }
  commands::HardwareArgs args = a.args;
  args.validate = !a.no_validate;
  args.trajectory = !a.no_trajectory;
  ProgressLine progress(a.c.command, ProgressLine::Wanted(a.c.quiet));
  commands::HardwareRun r = commands::Hardware(
      Loader(a.c), [&a] { return LoadRobotProfile(a.profile); }, Options(a.c, progress), args);
  progress.Done();
  if (!a.out.empty()) {
    WriteRules rules;
    rules.inputs = {a.c.file, a.profile};
    rules.context = "--out ";
    WriteFileAtomically(a.out, r.ros2_params, rules);
    r.out.json["ros2_params"] = a.out;
    r.out.text += "ROS 2 parameters: " + a.out + " (node " + args.node_name + "; load with --params-file)\n";
  }
  Print(a.c, r.out);
  return r.out.exit_code;
}

}  // namespace

std::vector<Command> RegisterHardwareCommands(CLI::App& app) {
  auto a = std::make_shared<HardwareArgs>();  // owned by run(), as commands.h asks
  CLI::App* cmd = AddFile(
      app, "hardware",
      "Gains for a robot profile, every requirement certified (theorem, wheel speed, sampling, final error, noise), "
      "validated on simulated robots; exit 0/1/3 as certify",
      a->c);
  cmd->add_option("--profile", a->profile,
                  "Robot profile (JSON: model, limits, control_rate, bearing_noise, latency, T; see README)")
      ->required();
  AddOverrides(cmd, a->c,
               {"Certify this a (with --b --h --T-bar) instead of searching", "Certify this b (with --a --h --T-bar)",
                "Certify this h (with --a --b --T-bar)", "Not accepted: T is the profile's",
                "Certify this T_bar > T (with --a --b --h)", kOverrideHelp.gamma});
  cmd->add_option("--out", a->out, "Write the ROS 2 parameters file (FILE.yaml, atomically)");
  cmd->add_option("--node-name", a->args.node_name,
                  "Node name in the parameters file (default bearing_formation_controller)");
  cmd->add_flag("--force", a->force, "Replace an existing --out file");
  cmd->add_option("--runs", a->args.validation.runs, "Validation runs (default 64)");
  cmd->add_option("--seed", a->args.validation.seed, "Validation seed (default 1); the same seed gives the same runs");
  cmd->add_option("--threads", a->args.validation.threads,
                  "Validation threads (0 = all cores); results do not depend on it");
  cmd->add_flag("--no-validate", a->no_validate, "Skip the validation Monte Carlo");
  cmd->add_flag("--no-trajectory", a->no_trajectory,
                "Skip the trajectory certificate (the second route: tube-proved collision, peak and final error, "
                "its gain search and re-verification); the condition bounds alone, faster");
  return {Command{cmd, [a]() { return RunHardwareCommand(*a); }}};
}

}  // namespace bearing_cert::apps
