// reference/cli/commands.hpp: the subcommands of the `polyhit` tool.
#pragma once

#include <CLI/CLI.hpp>

namespace polyhit::cli {

void add_trace(CLI::App& app);
void add_info(CLI::App& app);
void add_demo(CLI::App& app);
void add_fuzz(CLI::App& app);
void add_sweep(CLI::App& app);

}  // namespace polyhit::cli
