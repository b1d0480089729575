// polyhit info: the version, the ISAs this CPU supports, and the one `best` picks.
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "polyhit/polyhit.hpp"

namespace polyhit::cli {

void add_info(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("info", "Show the version and the ISAs of this CPU");
  cmd->callback([] {
    std::cout << "polyhit " << version << "\n";
    std::cout << "supported ISAs:";
    for (Isa isa : supported_isas()) std::cout << ' ' << to_string(isa);
    std::cout << "\nbest: " << to_string(best_isa());
    if (const char* env = std::getenv("POLYHIT_ISA"); env && *env) std::cout << " (POLYHIT_ISA=" << env << ")";
    std::cout << "\nlanes: " << lane_count(best_isa()) << "\n";
  });
}

}  // namespace polyhit::cli
