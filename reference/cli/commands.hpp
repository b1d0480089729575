// reference/cli/commands.hpp: the subcommands of the `polyhit` tool.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace polyhit::cli {

void add_trace(CLI::App& app);
void add_info(CLI::App& app);
void add_demo(CLI::App& app);
void add_fuzz(CLI::App& app);
void add_sweep(CLI::App& app);
void add_inside(CLI::App& app);

// --model auto|soup|blocks|embree, the same names and check on every subcommand.
inline CLI::Option* add_model_option(CLI::App* cmd, std::string& model, const std::string& what) {
  return cmd->add_option("--model", model, what)->check(CLI::IsMember({"auto", "soup", "blocks", "embree"}));
}

}  // namespace polyhit::cli
