// bearing_cert._core: the compiled half of the Python module (apps/python).
// Each function does what one CLI subcommand does (apps/bearing_cert.cc,
// apps/analysis_commands.cc, apps/hardware_command.cc): resolve the Problem,
// call the same library entry point, render with the same renderer and stamp
// the same envelope. It returns the JSON text, the text report and the exit
// status the CLI would give; the Python layer (bearing_cert/__init__.py) turns
// them into result objects. No mathematics lives here.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cctype>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/campaign.h"
#include "analysis/hardware.h"
#include "analysis/json_contract.h"
#include "analysis/pipeline.h"
#include "analysis/simulate.h"
#include "lib/errors.h"
#include "lib/formation_io.h"
#include "lib/problem.h"
#include "lib/robot_profile.h"
#include "lib/sha256.h"
#include "reports/hardware_render.h"
#include "reports/render.h"
#include "reports/versions.h"

namespace py = pybind11;
namespace bc = bearing_cert;
namespace an = bearing_cert::analysis;

namespace {

using OptD = std::optional<double>;

/// What a subcommand printed: its --json object (envelope included), its text
/// report and its exit status.
struct Outcome {
  std::string json;
  std::string text;
  int exit_code = 0;
};

Outcome Finish(nlohmann::json j, const std::string& command, const std::string& input_sha256, std::string text,
               int exit_code) {
  bc::contract::Stamp(j, command, bc::ToolVersion(), input_sha256);
  return {j.dump(), std::move(text), exit_code};
}

py::dict ToPy(const Outcome& o) {
  py::dict d;
  d["json"] = o.json;
  d["text"] = o.text;
  d["exit_code"] = o.exit_code;
  return d;
}

/// --spectrum-path, with the CLI's choices.
bc::SpectrumOptions SpectrumOpts(const std::string& path) {
  bc::SpectrumOptions o;
  if (path == "dense") {
    o.path = bc::SpectrumOptions::Path::kDense;
  } else if (path == "sparse") {
    o.path = bc::SpectrumOptions::Path::kSparse;
  } else if (path != "auto") {
    throw bc::InputError("spectrum_path " + path + ": must be auto, dense or sparse");
  }
  return o;
}

/// --a --b --h --T --T-bar --gamma.
bc::Overrides MakeOverrides(OptD a, OptD b, OptD h, OptD T, OptD T_bar, OptD gamma) {
  bc::Overrides o;
  o.gains = bc::GainSpec{a, b, h, T, T_bar};
  o.gamma = gamma;
  return o;
}

/// The CLI's --json/text pair of `check`.
Outcome Check(const bc::Source& src, const std::string& spectrum_path) {
  bc::AssessOptions o;
  o.spectrum = SpectrumOpts(spectrum_path);
  o.check = true;
  const bc::Problem p = bc::ResolveProblem(src, bc::Overrides{}, bc::Needs::kTarget);
  const bc::Assessment a = bc::Assess(p, o);
  return Finish(bc::CheckJson(p.formation(), a.spectrum, *a.check), "check", p.source.sha256,
                bc::CheckText(p.formation(), a.spectrum, *a.check), 0);
}

/// `design` (certify = false) or `certify`.
Outcome DesignOrCertify(const bc::Source& src, bool certify, const bc::Overrides& ov, bool normalize,
                        const std::string& spectrum_path) {
  bc::AssessOptions o;
  o.spectrum = SpectrumOpts(spectrum_path);
  o.certify.normalize = normalize;
  o.design = true;
  o.certificate = true;
  const bc::Problem p = bc::ResolveProblem(src, ov, bc::Needs::kControl);
  const bc::Assessment a = bc::Assess(p, o);
  const bc::Formation& f = p.formation();
  if (certify)
    return Finish(bc::CertifyJson(f, a.spectrum, *a.design, *a.certificate), "certify", p.source.sha256,
                  bc::CertifyText(f, a.spectrum, *a.design, *a.certificate), a.certificate->ExitCode());
  return Finish(bc::DesignJson(f, a.spectrum, *a.design, *a.certificate), "design", p.source.sha256,
                bc::DesignText(f, a.spectrum, *a.design, *a.certificate), 0);
}

/// The recorded rows of a simulation as numpy arrays.
py::dict Trajectory(const an::SimulationResult& r) {
  const py::ssize_t rows = static_cast<py::ssize_t>(r.rows.size());
  const py::ssize_t dn = rows ? static_cast<py::ssize_t>(r.rows.front().p.size()) : 0;
  const py::ssize_t n = rows ? static_cast<py::ssize_t>(r.rows.front().u_agent.size()) : 0;
  py::array_t<double> t(rows), t_remaining(rows), s(rows), delta_norm(rows), u_norm(rows), min_distance(rows);
  py::array_t<double> p({rows, dn}), u_agent({rows, n});
  auto tv = t.mutable_unchecked<1>(), trv = t_remaining.mutable_unchecked<1>(), sv = s.mutable_unchecked<1>();
  auto dv = delta_norm.mutable_unchecked<1>(), uv = u_norm.mutable_unchecked<1>();
  auto mv = min_distance.mutable_unchecked<1>();
  auto pv = p.mutable_unchecked<2>();
  auto av = u_agent.mutable_unchecked<2>();
  py::list phase;
  for (py::ssize_t k = 0; k < rows; ++k) {
    const an::TrajectoryRow& row = r.rows[static_cast<size_t>(k)];
    phase.append(row.phase);
    tv(k) = row.t;
    trv(k) = row.t_remaining;
    sv(k) = row.s;
    dv(k) = row.delta_norm;
    uv(k) = row.u_norm;
    mv(k) = row.min_distance;
    for (py::ssize_t q = 0; q < dn && q < static_cast<py::ssize_t>(row.p.size()); ++q) pv(k, q) = row.p[q];
    for (py::ssize_t i = 0; i < n && i < static_cast<py::ssize_t>(row.u_agent.size()); ++i)
      av(k, i) = row.u_agent[static_cast<size_t>(i)];
  }
  py::dict d;
  d["phase"] = phase;
  d["t"] = t;
  d["t_remaining"] = t_remaining;
  d["s"] = s;
  d["p"] = p;
  d["delta_norm"] = delta_norm;
  d["u_agent"] = u_agent;
  d["u_norm"] = u_norm;
  d["min_distance"] = min_distance;
  return d;
}

/// The options of `simulate` (None: the CLI's default).
struct SimulateArgs {
  std::string method = "fehlberg78";
  std::string coordinates = "polar";
  OptD rtol, tolerance, post_time, s_max;
  std::optional<int> grid;
  bool project = true;
};

an::SimulateOptions SimOptions(const SimulateArgs& a) {
  an::SimulateOptions o;
  if (a.method == "dopri5") {
    o.method = an::SimulateOptions::Method::kDopri5;
  } else if (a.method != "fehlberg78") {
    throw bc::InputError("method " + a.method + ": must be fehlberg78 or dopri5");
  }
  if (a.coordinates == "deviation") {
    o.coordinates = an::SimulateOptions::Coordinates::kDeviation;
  } else if (a.coordinates != "polar") {
    throw bc::InputError("coordinates " + a.coordinates + ": must be polar or deviation");
  }
  if (a.rtol) o.rtol = *a.rtol;
  if (a.tolerance) o.tolerance = *a.tolerance;
  if (a.post_time) o.post_time = *a.post_time;
  if (a.s_max) o.s_max = *a.s_max;
  if (a.grid) o.grid = *a.grid;
  o.project = a.project;
  o.record = true;  // the rows become the trajectory arrays (the CLI keeps them for --out)
  o.Validate();
  return o;
}

/// `simulate`: the CLI's object and text, plus the trajectory.
std::pair<Outcome, an::SimulationResult> Simulate(const bc::Source& src, const bc::Overrides& ov,
                                                  const std::string& spectrum_path, const SimulateArgs& args) {
  bc::AssessOptions ao;
  ao.spectrum = SpectrumOpts(spectrum_path);
  ao.simulate = SimOptions(args);
  ao.design = true;  // the envelope (11) and the peak bound are judged against design's estimates
  ao.simulation = true;
  const bc::Problem p = bc::ResolveProblem(src, ov, bc::Needs::kControl);
  const bc::Formation& f = p.formation();
  bc::Assessment as = bc::Assess(p, ao);
  an::SimulationResult r = std::move(*as.simulation);
  nlohmann::json j = r.ToJson();
  j["name"] = f.name;
  Outcome out = Finish(std::move(j), "simulate", p.source.sha256, "Formation: " + f.name + "\n" + r.FullReport(),
                       r.status == an::SimulationStatus::kFailed ? 1 : 0);
  return {std::move(out), std::move(r)};
}

/// The options of `campaign` (None: the CLI's default).
struct CampaignArgs {
  std::optional<int> samples, threads, falsify_evals;
  std::optional<std::uint64_t> seed, sample_seed;
  OptD radius, rtol;
  bool falsify = true;
};

/// `campaign`, or `campaign --sample-seed` (then also the sample's trajectory).
std::pair<Outcome, std::optional<an::SimulationResult>> Campaign(const bc::Source& src, const bc::Overrides& ov,
                                                                 const std::string& spectrum_path,
                                                                 const CampaignArgs& a) {
  bc::AssessOptions ao;
  ao.spectrum = SpectrumOpts(spectrum_path);
  // The campaign draws its own starts: the gains and gamma are required, the
  // file's p0 is not (the falsifier also tries it when the file gives one).
  const bc::Problem problem = bc::ResolveProblem(src, ov, bc::Needs::kGains);
  const bc::Formation& f = problem.formation();
  const bc::Gains gains = problem.gains;
  const double gamma = problem.gamma;
  an::CampaignOptions o;
  o.samples = a.samples.value_or(100);
  o.seed = a.seed.value_or(1);
  o.threads = a.threads.value_or(0);
  if (a.radius) o.radius_fraction = *a.radius;
  o.falsify = a.falsify;
  if (a.falsify_evals) o.falsify_maxeval = *a.falsify_evals;
  if (a.rtol) o.simulate.rtol = *a.rtol;
  o.Validate();
  const bc::SpectrumResult s = bc::Assess(problem, ao).spectrum;
  if (a.sample_seed) {
    bc::Formation fs = f;
    fs.initial = an::DrawStart(f, o.radius_fraction, *a.sample_seed);
    an::SimulateOptions so = o.simulate;
    so.record = true;  // the trajectory arrays; the figures do not depend on it
    an::SimulationResult r = an::Simulate(fs, s, so);
    Outcome out = Finish(
        an::SampleJson(f, r, *fs.initial, *a.sample_seed), "campaign", problem.source.sha256,
        "Formation: " + f.name + ", campaign sample seed " + std::to_string(*a.sample_seed) + "\n" + r.FullReport(),
        r.status == an::SimulationStatus::kFailed ? 1 : 0);
    return {std::move(out), std::move(r)};
  }
  const an::CampaignResult r = an::RunCampaign(f, s, o);
  nlohmann::json j = r.ToJson();
  j["name"] = f.name;
  j["gains"] = bc::contract::GainsJson(gains);
  j["gamma"] = gamma;
  return {Finish(std::move(j), "campaign", problem.source.sha256, "Formation: " + f.name + "\n" + r.FullReport(),
                 r.falsifier.exceeded ? 1 : 0),
          std::nullopt};
}

bool ValidNodeName(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char ch : s)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_')) return false;
  return true;
}

/// The options of `hardware` (None: the CLI's default).
struct HardwareArgs {
  OptD a, b, h, T_bar, gamma;
  std::optional<int> runs, threads;
  std::optional<std::uint64_t> seed;
  bool validate = true;
  std::string node_name = "bearing_formation_controller";
};

/// `hardware`: the CLI's object and text, and the ROS 2 parameters file `--out` would write.
std::pair<Outcome, std::string> Hardware(const bc::Source& src, const bc::ProfileSource& ps,
                                         const std::string& spectrum_path, const HardwareArgs& a) {
  if (!ValidNodeName(a.node_name))
    throw bc::InputError("--node-name " + a.node_name +
                         ": must be a ROS 2 node name (letters, digits, _; not starting with a digit)");
  const int n_given = a.a.has_value() + a.b.has_value() + a.h.has_value() + a.T_bar.has_value();
  if (n_given != 0 && n_given != 4)
    throw bc::InputError(
        "hardware: give all of --a --b --h --T-bar to certify fixed gains, or none to let the search choose them");
  // The file's gains are not used (it may have none, or another T): the search or the flags give them.
  bc::Overrides ov;
  ov.gamma = a.gamma;
  const bc::Problem p = bc::ResolveProblem(src, ov, bc::Needs::kTarget);
  an::HardwareOptions o;
  o.spectrum = SpectrumOpts(spectrum_path);
  if (n_given == 4) {
    bc::Gains g;
    g.a = *a.a;
    g.b = *a.b;
    g.h = *a.h;
    g.T = ps.profile.T;
    g.T_bar = *a.T_bar;
    bc::ValidateGains(bc::GainSpec{g.a, g.b, g.h, g.T, g.T_bar}, std::nullopt);
    o.fixed = g;
  }
  o.validate = a.validate;
  if (a.runs) o.validation.runs = *a.runs;
  if (a.seed) o.validation.seed = *a.seed;
  if (a.threads) o.validation.threads = *a.threads;
  const an::HardwareResult r = an::RunHardware(p, ps.profile, o);
  nlohmann::json j = bc::HardwareJson(p.formation(), ps, r);
  const std::string yaml = bc::Ros2ParamsYaml(r, ps.profile, a.node_name, j["certificate_sha256"].get<std::string>(),
                                              p.source.sha256, ps.sha256);
  return {Finish(std::move(j), "hardware", p.source.sha256, bc::HardwareText(p.formation(), ps, r), r.ExitCode()),
          yaml};
}

/// Rows of a stacked vector p = col(p_1, ..., p_n) as an n×d array.
py::array_t<double> Rows(const bc::VecX& p, int d) {
  const py::ssize_t n = d > 0 ? static_cast<py::ssize_t>(p.size()) / d : 0;
  py::array_t<double> a({n, static_cast<py::ssize_t>(d)});
  auto v = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t c = 0; c < d; ++c) v(i, c) = p[i * d + c];
  return a;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "bearing_cert._core: the compiled core of the bearing_cert module (use bearing_cert, not this)";
  py::register_exception<bc::InputError>(m, "InputError", PyExc_ValueError);

  m.def("version", &bc::ToolVersion, "bearing-cert's version, as `bearing-cert --version` prints it");

  py::class_<bc::Source>(m, "Source", "A parsed formation with the identity of its bytes (lib/formation_io.h)")
      .def_readonly("path", &bc::Source::path)
      .def_readonly("sha256", &bc::Source::sha256)
      .def_property_readonly("name", [](const bc::Source& s) { return s.formation.name; })
      .def_property_readonly("dimension", [](const bc::Source& s) { return s.formation.d; })
      .def_property_readonly("n", [](const bc::Source& s) { return s.formation.n(); })
      .def_property_readonly("m", [](const bc::Source& s) { return s.formation.m(); })
      .def_property_readonly("target", [](const bc::Source& s) { return Rows(s.formation.target, s.formation.d); })
      .def_property_readonly("edges",
                             [](const bc::Source& s) {
                               const auto m_edges = static_cast<py::ssize_t>(s.formation.edges.size());
                               py::array_t<int> a({m_edges, static_cast<py::ssize_t>(2)});
                               auto v = a.mutable_unchecked<2>();
                               for (py::ssize_t k = 0; k < m_edges; ++k) {
                                 v(k, 0) = s.formation.edges[static_cast<size_t>(k)].i;
                                 v(k, 1) = s.formation.edges[static_cast<size_t>(k)].j;
                               }
                               return a;
                             })
      .def_property_readonly("leaders", [](const bc::Source& s) { return s.formation.leaders; })
      .def_property_readonly("initial",
                             [](const bc::Source& s) -> py::object {
                               if (!s.formation.initial) return py::none();
                               return Rows(*s.formation.initial, s.formation.d);
                             })
      .def_property_readonly("gains",
                             [](const bc::Source& s) {
                               py::dict d;
                               const bc::GainSpec& g = s.formation.gains;
                               if (g.a) d["a"] = *g.a;
                               if (g.b) d["b"] = *g.b;
                               if (g.h) d["h"] = *g.h;
                               if (g.T) d["T"] = *g.T;
                               if (g.T_bar) d["T_bar"] = *g.T_bar;
                               return d;
                             })
      .def_property_readonly("gamma", [](const bc::Source& s) { return s.formation.gamma; })
      .def("to_json", [](const bc::Source& s) { return bc::FormationToJson(s.formation); });

  m.def(
      "load_source", [](const std::string& path) { return bc::LoadSource(path); }, py::arg("path"),
      "Reads, hashes and parses a formation file (LoadSource)");
  m.def(
      "parse_source",
      [](const std::string& text, const std::string& source) {
        bc::Source s;
        s.path = source;
        s.sha256 = bc::Sha256Hex(text);
        s.formation = bc::ParseFormation(text, source);
        return s;
      },
      py::arg("text"), py::arg("source"), "Hashes and parses formation JSON text (ParseFormation)");

  py::class_<bc::ProfileSource>(m, "ProfileSource", "A parsed robot profile with its identity (lib/robot_profile.h)")
      .def_readonly("path", &bc::ProfileSource::path)
      .def_readonly("sha256", &bc::ProfileSource::sha256)
      .def_property_readonly("name", [](const bc::ProfileSource& s) { return s.profile.name; });
  m.def(
      "load_profile", [](const std::string& path) { return bc::LoadRobotProfile(path); }, py::arg("path"));
  m.def(
      "parse_profile",
      [](const std::string& text, const std::string& source) {
        bc::ProfileSource s;
        s.path = source;
        s.sha256 = bc::Sha256Hex(text);
        s.profile = bc::ParseRobotProfile(text, source);
        return s;
      },
      py::arg("text"), py::arg("source"));

  m.def(
      "check",
      [](const bc::Source& src, const std::string& spectrum_path) {
        Outcome o;
        {
          py::gil_scoped_release nogil;
          o = Check(src, spectrum_path);
        }
        return ToPy(o);
      },
      py::arg("source"), py::arg("spectrum_path") = "auto");

  m.def(
      "design_or_certify",
      [](const bc::Source& src, bool certify, OptD a, OptD b, OptD h, OptD T, OptD T_bar, OptD gamma, bool normalize,
         const std::string& spectrum_path) {
        Outcome o;
        {
          py::gil_scoped_release nogil;
          o = DesignOrCertify(src, certify, MakeOverrides(a, b, h, T, T_bar, gamma), normalize, spectrum_path);
        }
        return ToPy(o);
      },
      py::arg("source"), py::arg("certify"), py::arg("a") = py::none(), py::arg("b") = py::none(),
      py::arg("h") = py::none(), py::arg("T") = py::none(), py::arg("T_bar") = py::none(),
      py::arg("gamma") = py::none(), py::arg("normalize") = false, py::arg("spectrum_path") = "auto");

  m.def(
      "simulate",
      [](const bc::Source& src, OptD a, OptD b, OptD h, OptD T, OptD T_bar, OptD gamma,
         const std::string& spectrum_path, const std::string& method, const std::string& coordinates, OptD rtol,
         OptD tolerance, OptD post_time, OptD s_max, std::optional<int> grid, bool project) {
        SimulateArgs args;
        args.method = method;
        args.coordinates = coordinates;
        args.rtol = rtol;
        args.tolerance = tolerance;
        args.post_time = post_time;
        args.s_max = s_max;
        args.grid = grid;
        args.project = project;
        std::optional<std::pair<Outcome, an::SimulationResult>> r;
        {
          py::gil_scoped_release nogil;
          r = Simulate(src, MakeOverrides(a, b, h, T, T_bar, gamma), spectrum_path, args);
        }
        py::dict d = ToPy(r->first);
        d["trajectory"] = Trajectory(r->second);
        return d;
      },
      py::arg("source"), py::arg("a") = py::none(), py::arg("b") = py::none(), py::arg("h") = py::none(),
      py::arg("T") = py::none(), py::arg("T_bar") = py::none(), py::arg("gamma") = py::none(),
      py::arg("spectrum_path") = "auto", py::arg("method") = "fehlberg78", py::arg("coordinates") = "polar",
      py::arg("rtol") = py::none(), py::arg("tolerance") = py::none(), py::arg("post_time") = py::none(),
      py::arg("s_max") = py::none(), py::arg("grid") = py::none(), py::arg("project") = true);

  m.def(
      "campaign",
      [](const bc::Source& src, OptD a, OptD b, OptD h, OptD T, OptD T_bar, OptD gamma,
         const std::string& spectrum_path, std::optional<int> samples, std::optional<std::uint64_t> seed,
         std::optional<int> threads, OptD radius, bool falsify, std::optional<int> falsify_evals, OptD rtol,
         std::optional<std::uint64_t> sample_seed) {
        CampaignArgs args;
        args.samples = samples;
        args.seed = seed;
        args.threads = threads;
        args.radius = radius;
        args.falsify = falsify;
        args.falsify_evals = falsify_evals;
        args.rtol = rtol;
        args.sample_seed = sample_seed;
        std::optional<std::pair<Outcome, std::optional<an::SimulationResult>>> r;
        {
          py::gil_scoped_release nogil;
          r = Campaign(src, MakeOverrides(a, b, h, T, T_bar, gamma), spectrum_path, args);
        }
        py::dict d = ToPy(r->first);
        if (r->second) d["trajectory"] = Trajectory(*r->second);
        return d;
      },
      py::arg("source"), py::arg("a") = py::none(), py::arg("b") = py::none(), py::arg("h") = py::none(),
      py::arg("T") = py::none(), py::arg("T_bar") = py::none(), py::arg("gamma") = py::none(),
      py::arg("spectrum_path") = "auto", py::arg("samples") = py::none(), py::arg("seed") = py::none(),
      py::arg("threads") = py::none(), py::arg("radius") = py::none(), py::arg("falsify") = true,
      py::arg("falsify_evals") = py::none(), py::arg("rtol") = py::none(), py::arg("sample_seed") = py::none());

  m.def(
      "hardware",
      [](const bc::Source& src, const bc::ProfileSource& profile, OptD a, OptD b, OptD h, OptD T_bar, OptD gamma,
         const std::string& spectrum_path, std::optional<int> runs, std::optional<std::uint64_t> seed,
         std::optional<int> threads, bool validate, const std::string& node_name) {
        HardwareArgs args;
        args.a = a;
        args.b = b;
        args.h = h;
        args.T_bar = T_bar;
        args.gamma = gamma;
        args.runs = runs;
        args.seed = seed;
        args.threads = threads;
        args.validate = validate;
        args.node_name = node_name;
        std::optional<std::pair<Outcome, std::string>> r;
        {
          py::gil_scoped_release nogil;
          r = Hardware(src, profile, spectrum_path, args);
        }
        py::dict d = ToPy(r->first);
        d["ros2_params"] = r->second;
        return d;
      },
      py::arg("source"), py::arg("profile"), py::arg("a") = py::none(), py::arg("b") = py::none(),
      py::arg("h") = py::none(), py::arg("T_bar") = py::none(), py::arg("gamma") = py::none(),
      py::arg("spectrum_path") = "auto", py::arg("runs") = py::none(), py::arg("seed") = py::none(),
      py::arg("threads") = py::none(), py::arg("validate") = true,
      py::arg("node_name") = "bearing_formation_controller");
}
