#include "cli/analysis_command.hpp"

#include "cli/run_log.hpp"
#include "cli/version.hpp"

#include "analysis/discretization.hpp"
#include "analysis/io/results.hpp"
#include "analysis/io/scene_file.hpp"
#include "contact/io/contact_results.hpp"
#include "contact/io/contact_scene.hpp"
#include "geometry/error.hpp"
#include "geometry/io/file_utilities.hpp"
#include "geometry/refinement_options.hpp"

#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <omp.h>
#include <optional>
#include <sstream>

namespace mortise {
namespace {

/// Set by SIGINT or SIGTERM: the run stops before its next Newton iteration (a second signal
/// ends the process at once).
volatile std::sig_atomic_t stop_signal = 0;

void on_stop_signal(int signal) {
  stop_signal = signal;
}

void stop_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

/// The iterations of each increment of a step cut back into several ("" for one increment), and
/// how many were continuation increments: the step's line counts only its last.
std::string substeps_text(const StepRecord& step) {
  std::string text;
  if (step.substep_iterations.size() >= 2) {
    text = "  (increments of";
    for (const int n : step.substep_iterations)
      text += " " + std::to_string(n);
    text += " iterations";
    if (step.arc_increments)
      text += "; " + std::to_string(step.arc_increments) + " of them along the path past a fold";
    text += ")";
  }
  if (step.relaxation_iterations)
    text += "  (relaxed across a snap in " + std::to_string(step.relaxation_iterations) +
            " damped updates)";
  return text;
}

/// `analyze --check`: what the scene would run, its size and the memory in use, and nothing else.
void report_check(const std::string& file, const Scene& scene, const StaticSolver& solver,
                  const MortarContact* contact) {
  const long nnz = solver.bulk_tangent_nonzeros();
  std::cout << file << ": the scene is valid\n  " << scene.bodies.size() << " bod"
            << (scene.bodies.size() == 1 ? "y" : "ies") << ":";
  for (const Body& body : scene.bodies)
    std::cout << " " << body.name << " (" << body.mesh.n_nodes() << " nodes, "
              << body.mesh.elements.size() << " elements)";
  std::cout << "\n  " << solver.dofs().n_dofs << " dofs";
  if (contact)
    std::cout << " + " << contact->n_unknowns() << " contact multipliers";
  std::cout << ", " << scene.steps << " step" << (scene.steps == 1 ? "" : "s") << ", "
            << solver.linear_solver_name() << "\n";
  if (contact)
    for (const ContactPair& pair : contact->pairs())
      std::cout << "  contact " << pair.name << ": "
                << (pair.method == ContactMethod::penalty ? "penalty" : "augmented Lagrangian")
                << ", " << pair.slave.n_points() << " slave control points, "
                << pair.slave.facets.size() << " facets\n";
  std::cout
      << "  the bulk tangent: " << nnz << " nonzeros (" << std::setprecision(3)
      << nnz * 12.0 / (1 << 20)
      << " MiB; a direct factorization needs several times that), peak resident memory so far "
      << std::setprecision(4) << peak_resident_mebibytes() << " MiB\n"
      << "  nothing solved or written (--check)\n";
}

} // namespace

void add_analysis_command(CLI::App& app, std::function<int()>& run) {
  struct Options {
    std::string scene, output;
    std::vector<std::string> overrides;
    int threads = 0;
    bool quiet = false, verbose = false, check = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* analyze = app.add_subcommand(
      "analyze", "Run an analysis scene (docs/scene-format.md) and write its results: per body "
                 "and step a .vtu of the deformed geometry with displacement, Cauchy stress, von "
                 "Mises stress and J, a .pvd time series, reactions.csv and summary.json. "
                 "Example: mortise analyze samples/lame/lame.json -o out/lame");
  analyze->add_option("scene", o->scene, "Scene file (.json)")->required();
  analyze->add_option("-o,--output", o->output,
                      "Output directory (default: out/ and the scene file's stem)");
  analyze->add_option("--threads", o->threads, "OpenMP threads for the assembly (default: all)")
      ->check(CLI::Range(1, 4096));
  analyze
      ->add_option("--max-control-points", refinement_limit(),
                   "The most control points a body's refinement may make (default 1e8: about "
                   "3 GiB of coordinates alone); past it the scene is refused before anything "
                   "is allocated")
      ->check(CLI::PositiveNumber);
  analyze
      ->add_option_function<double>(
          "--max-memory", [](double gib) { memory_limit() = gib * (1 << 30); },
          "The most memory (GiB) a body's elements and tangent may take by mortise's estimate "
          "(default: the machine's physical memory); past it the scene is refused before the "
          "body is discretized")
      ->check(CLI::PositiveNumber);
  analyze->add_flag("-q,--quiet", o->quiet, "Print only the summary");
  analyze->add_flag("-v,--verbose", o->verbose, "Print every Newton iteration");
  analyze->add_option("--set", o->overrides,
                      "Change the scene before it is read: PATH=VALUE, PATH a JSON path into "
                      "the scene (e.g. --set steps=5 --set contact[0].eps_N=100); repeatable");
  analyze->add_flag("--check", o->check,
                    "Read and discretize the scene, print what would run (bodies, dofs, steps, "
                    "contact pairs, the tangent's size and the memory so far) and stop: nothing "
                    "is solved or written");
  analyze->callback([&run, o] {
    run = [o] {
      const auto start = std::chrono::steady_clock::now();
      if (o->threads > 0)
        omp_set_num_threads(o->threads);
      std::optional<PhaseTimer> discretizing(std::in_place, Phase::discretize);
      const std::string scene_text =
          apply_overrides(read_text_file(o->scene), o->scene, o->overrides);
      const Scene scene =
          parse_scene(scene_text, o->scene, std::filesystem::path(o->scene).parent_path().string());
      const std::string directory =
          o->output.empty() ? "out/" + std::filesystem::path(o->scene).stem().string() : o->output;
      ContactScene contact_scene = read_contact(scene);
      discretizing.reset();
      StaticSolver solver(scene.bodies, scene.loads, scene.newton, scene.linear_solver);
      // Contact adds multipliers and its share of the system; a scene without pairs has none.
      std::optional<MortarContact> contact;
      std::optional<ContactResultWriter> contact_writer;
      if (!contact_scene.pairs.empty()) {
        contact.emplace(std::move(contact_scene.pairs), solver.dofs());
        solver.add_contribution(*contact);
        if (!o->check)
          contact_writer.emplace(scene, contact_scene, directory);
      }
      if (o->check) {
        report_check(o->scene, scene, solver, contact ? &*contact : nullptr);
        return 0;
      }
      ResultWriter writer(scene, directory);
      // Everything printed from here, and every Newton iteration, also goes to OUT/mortise.log
      // (it lives until the process ends, so that main's error line goes in too).
      static std::unique_ptr<RunLog> run_log;
      {
        const std::time_t now = std::time(nullptr);
        std::ostringstream header;
        header << "mortise analyze " << o->scene << ", started "
               << std::put_time(std::localtime(&now), "%Y-%m-%d %H:%M:%S") << "\n"
               << version_text() << "\nthe scene"
               << (o->overrides.empty() ? "" : " with the --set overrides") << ":\n"
               << scene_text << (scene_text.ends_with('\n') ? "" : "\n") << "\n";
        run_log = std::make_unique<RunLog>(directory + "/mortise.log", header.str());
        writer.add_file("mortise.log");
      }
      stop_on_signals();
      solver.set_stop_request([] { return stop_signal != 0; });
      const Verbosity verbosity =
          o->quiet ? Verbosity::quiet : (o->verbose ? Verbosity::verbose : Verbosity::normal);
      if (!o->quiet) {
        for (const std::string& note : scene.notes)
          std::cout << "note: " << note << "\n";
        std::cout << o->scene << ": " << scene.bodies.size() << " bod"
                  << (scene.bodies.size() == 1 ? "y" : "ies") << ", " << solver.dofs().n_dofs
                  << " dofs, " << scene.steps << " step" << (scene.steps == 1 ? "" : "s") << ", "
                  << solver.linear_solver_name() << "\n";
        if (contact)
          for (std::size_t k = 0; k < contact->pairs().size(); ++k) {
            const ContactPair& pair = contact->pairs()[k];
            std::cout << "  contact " << pair.name << ": "
                      << (pair.method == ContactMethod::penalty ? "penalty"
                                                                : "augmented Lagrangian")
                      << ", eps_N " << pair.eps_N << ", " << pair.slave.n_points()
                      << " slave control points, " << pair.slave.facets.size() << " facets x "
                      << pair.slave.n_gauss << "x" << pair.slave.n_gauss << " Gauss points\n";
          }
      }
      // Only the step summaries unless -v: Newton's lines go to the log file (and, on a
      // terminal, to one live line).
      std::ostream& log =
          verbosity == Verbosity::verbose
              ? std::cout
              : run_log->iterations(verbosity == Verbosity::normal && stdout_is_terminal());
      StepRecord writing; // the step whose results are being written
      StepRecord last;
      try {
        last = solver.run(
            scene.steps,
            [&](const StepRecord& step) {
              writing = step;
              const bool vtu = scene.output.vtu &&
                               (step.step % scene.output.every == 0 || step.step == scene.steps);
              if (contact)
                contact_writer->write_step(step, solver, *contact, vtu, writer);
              writer.write_step(step, solver, vtu);
              run_log->end_live_line();
              if (verbosity != Verbosity::quiet) {
                const double elapsed =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                std::cout << "step " << step.step << "/" << scene.steps << "  t = " << step.time
                          << "  " << step.iterations.size() - 1 << " iterations, |r| "
                          << std::scientific << std::setprecision(2)
                          << step.iterations.front().residual << " -> "
                          << step.iterations.back().residual << std::defaultfloat
                          << (step.cutbacks ? "  (" + std::to_string(step.cutbacks) + " cutbacks)"
                                            : "")
                          << substeps_text(step) << "  " << readable_seconds(elapsed) << "\n";
                if (contact)
                  for (std::size_t k = 0; k < contact->pairs().size(); ++k) {
                    const ContactState& c = contact->states()[k];
                    std::cout << "  " << contact->pairs()[k].name << ": " << c.n_active
                              << " active, force [" << std::setprecision(6) << c.force.x() << ", "
                              << c.force.y() << ", " << c.force.z() << "]"
                              << (c.n_failed
                                      ? ", " + std::to_string(c.n_failed) + " projections failed"
                                      : "")
                              << "\n";
                  }
                std::cout.flush(); // a step's lines as soon as it is done, also into a file
              }
            },
            Verbosity::verbose, log);
      } catch (const Error& e) {
        // An output that cannot be written (a full disk): summary.json says so, if it still can.
        writing.failure = e.what();
        writing.converged = false;
        try {
          writer.finish(
              solver, &writing,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        } catch (const Error&) {
        }
        throw;
      }
      double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      // Where the time went: the phase table (wall seconds from the start, CPU of the process).
      auto print_times = [&] {
        seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (!o->quiet)
          std::cout << "time per phase:\n"
                    << phase_table(phase_times(), seconds, process_cpu_seconds());
      };
      if (last.interrupted) {
        writer.finish(solver, &last, seconds);
        print_times();
        std::cerr << "mortise: " << o->scene << ": interrupted (" << strsignal(stop_signal)
                  << ") in step " << last.step << "/" << scene.steps << "; "
                  << (last.step > 1 ? "the results of the " + std::to_string(last.step - 1) +
                                          " converged step" + (last.step > 2 ? "s" : "") +
                                          " are in " + directory
                                    : "no step converged")
                  << "\n";
        return 130;
      }
      if (!last.converged) {
        writer.finish(solver, &last, seconds);
        print_times();
        const double residual = last.iterations.empty() ? 0.0 : last.iterations.back().residual;
        std::ostringstream message;
        if (last.fatal && last.iterations.empty() && last.time == 0.0) // (refused before solving)
          throw Error(o->scene + ": " + last.failure + "; nothing solved (" + directory +
                      "/summary.json says why)");
        message << o->scene << ": step " << last.step << "/" << scene.steps
                << " did not converge at t = " << last.time << " after " << last.cutbacks
                << " cutbacks: " << last.failure;
        if (!last.iterations.empty())
          message << " (last residual " << std::scientific << std::setprecision(3) << residual
                  << ")";
        if (last.step > 1)
          message << "; the results of the " << last.step - 1 << " converged step"
                  << (last.step > 2 ? "s" : "") << " are in " << directory;
        else
          message << "; no step converged (" << directory << "/summary.json says why)";
        throw Error(message.str());
      }
      writer.finish(solver, nullptr, seconds);
      print_times();
      std::cout << directory << ": " << scene.steps << " steps converged, " << solver.n_solves()
                << " linear solves, " << readable_seconds(seconds) << "\n";
      if (contact)
        for (std::size_t k = 0; k < contact->pairs().size(); ++k) {
          const std::optional<ProfileSummary>& p = contact_writer->profile(static_cast<int>(k));
          if (!p)
            continue;
          const std::optional<RadialProfile>& h = contact_scene.profiles[k];
          std::cout << "  " << contact->pairs()[k].name << ": peak pressure "
                    << std::setprecision(6) << p->peak_pressure << ", contact radius "
                    << p->contact_radius << ", min pressure " << p->min_pressure;
          if (h->hertz_a)
            std::cout << "\n    against Hertz (a " << *h->hertz_a << ", p0 " << *h->hertz_p0
                      << "): peak " << std::showpos << std::setprecision(3) << 100 * p->peak_error
                      << "%, radius " << 100 * p->radius_error << std::noshowpos
                      << "%, L2 error of p " << 100 * p->l2_error << "%, min pressure "
                      << p->min_pressure / *h->hertz_p0 << " p0";
          std::cout << "\n";
        }
      for (const ReactionGroup& group : scene.reaction_groups) {
        const Reaction r = solver.reaction(group);
        std::cout << "  reaction on " << group.name << ": [" << std::setprecision(6);
        for (int i = 0; i < 3; ++i) {
          std::cout << (i ? ", " : "");
          if (r.constrained[i])
            std::cout << r.force[i];
          else
            std::cout << "-";
        }
        std::cout << "]";
        if (r.moment)
          std::cout << ", moment about the given point [" << r.moment->x() << ", " << r.moment->y()
                    << ", " << r.moment->z() << "]";
        std::cout << "\n";
      }
      // The global balance: supports + loads + the contact forces of rigid masters = 0.
      const StaticSolver::Balance balance = solver.balance();
      Eigen::Vector3d rigid = Eigen::Vector3d::Zero();
      if (contact)
        for (std::size_t k = 0; k < contact->pairs().size(); ++k)
          if (contact->pairs()[k].master.rigid())
            rigid += contact->states()[k].force;
      const Eigen::Vector3d sum = balance.supports + balance.loads + rigid;
      const double scale = (balance.gross + rigid.cwiseAbs()).norm();
      if (scale > 0)
        std::cout << "  equilibrium: supports + loads"
                  << (contact ? " + rigid masters' contact" : "") << " = [" << std::setprecision(3)
                  << sum.x() << ", " << sum.y() << ", " << sum.z() << "], " << sum.norm() / scale
                  << " of the forces' gross magnitude\n";
      return 0;
    };
  });
}

} // namespace mortise
