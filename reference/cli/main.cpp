// polyhit: trace rays through a scene with any test, show the ISAs, fuzz against Embree,
// sweep where the methods fail, and decide which points are inside a closed mesh.
#include <iostream>

#include "commands.hpp"
#include "polyhit/polyhit.hpp"

int main(int argc, char** argv) {
  CLI::App app{"polyhit: ray/triangle and ray/polygon intersection kernels"};
  app.require_subcommand(1);
  polyhit::cli::add_trace(app);
  polyhit::cli::add_info(app);
  polyhit::cli::add_demo(app);
  polyhit::cli::add_fuzz(app);
  polyhit::cli::add_sweep(app);
  polyhit::cli::add_inside(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "polyhit: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
