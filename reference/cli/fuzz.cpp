// polyhit fuzz: hit for hit against Embree, every disagreement judged by the exact oracle.
#include <cstdlib>

#include "commands.hpp"
#include "fuzz/fuzz.hpp"

namespace polyhit::cli {

void add_fuzz(CLI::App& app) {
  auto a = std::make_shared<fuzz::Args>();
  CLI::App* cmd = app.add_subcommand("fuzz", "Fuzz every test against Embree, judged by exact arithmetic");
  cmd->add_option("--prims", a->prims, "triangles or polygons")->check(CLI::IsMember({"triangles", "polygons"}));
  cmd->add_option("--test", a->test, "A test name, or all");
  cmd->add_option("--isa", a->isa, "scalar, sse4_2, avx2, avx512, best, or all (the ones this CPU has)");
  add_model_option(cmd, a->model,
                   "The scene model whose answers are judged: auto, soup, blocks or embree; the others must match it bit for bit");
  cmd->add_option("--workload", a->workload,
                  "uniform, hit-heavy, miss-heavy, edge, vertex, grazing, far, degenerate, invalid "
                  "(polygons also: concave, self-intersecting), or all");
  cmd->add_option("--rays", a->rays, "Rays per workload");
  cmd->add_option("--seed", a->seed, "Seed of the scenes and rays");
  cmd->add_option("--threads", a->threads, "Threads (default: every core)");
  cmd->add_option("--embree-api", a->embree_api, "1, 4, 8, 16 or 1M")->check(CLI::IsMember({"1", "4", "8", "16", "1M"}));
  cmd->add_option("--embree-mode", a->embree_mode, "default or robust")->check(CLI::IsMember({"default", "robust"}));
  cmd->add_option("--embree-isa", a->embree_isa, "Force Embree's ISA (sse2, sse4.2, avx, avx2, avx512)");
  cmd->add_option("--scene", a->scene, "An OBJ scene for the soup workloads, instead of the generated ones");
  cmd->add_option("--json", a->json, "Write the table as JSON");
  cmd->add_option("--repro", a->repro, "Where to write a reproducer for every ray polyhit gets wrong");
  cmd->add_option("--replay", a->replay, "Rerun the reproducers in FILE and print the diagnosis");
  cmd->callback([a] { std::exit(a->replay.empty() ? fuzz::run(*a) : fuzz::replay(*a)); });
}

}  // namespace polyhit::cli
