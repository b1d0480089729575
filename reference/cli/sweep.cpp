// polyhit sweep: stability where the methods fail, judged by exact arithmetic.
#include <cstdlib>

#include "commands.hpp"
#include "sweep/sweep.hpp"

namespace polyhit::cli {

void add_sweep(CLI::App& app) {
  auto a = std::make_shared<sweep::Args>();
  CLI::App* cmd = app.add_subcommand("sweep", "Sweep one condition where the methods fail; every test and Embree, judged exactly");
  cmd->add_option("--sweep", a->sweep,
                  "edge-distance, shared-edges, grazing, magnitude, sliver, poly-shared-edges, poly-vertex-on-ray, "
                  "poly-concave, poly-self-intersecting, poly-nonplanar, poly-size, winding-angle-error, or all");
  cmd->add_option("--rays", a->rays, "Rays per sweep point");
  cmd->add_option("--seed", a->seed, "Seed of the scenes and rays");
  cmd->add_option("--threads", a->threads, "Threads (default: every core)");
  cmd->add_option("--isa", a->isa, "scalar, sse4_2, avx2, avx512, best, or all (the ones this CPU has)");
  add_model_option(cmd, a->model,
                   "The scene model whose answers are judged: auto, soup, blocks or embree; the others must match it bit for bit");
  cmd->add_option("--json", a->json, "Write one record per sweep point, test and ISA as JSON");
  cmd->add_option("--repro", a->repro,
                  "Write a reproducer (for polyhit fuzz --replay) for every ray a test gets wrong away from the boundary");
  cmd->add_flag("--check", a->check, "Exit 1 when a documented stability guarantee fails");
  cmd->callback([a] { std::exit(sweep::run(*a)); });
}

}  // namespace polyhit::cli
