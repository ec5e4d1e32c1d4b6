// Wall time and peak memory of drawing a coupled mode shape on a large rail, run by hand (not a test):
//   bench_placed_mode_shapes rail.mesh.h5 rail.modes.h5 out.vtu [wheelset.mesh.h5 wheelset.modes.h5]
// draws random coordinates of all stored modes on a left and a right rail (the centred S1002/UIC60
// placement), both of the one modes file, read once, and on the wheelset if given; prints the time and
// VmHWM.
#include <chrono>
#include <complex>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "modal/placed_mode_shapes.hpp"
#include "modal/reduced_model.hpp"
#include "solver/mode_shape_placement.hpp"
#include "synthetic_bodies.hpp"

int main(int argc, char** argv) {
  using namespace railmodal;
  if (argc != 4 && argc != 6) {
    std::cerr << "usage: bench_placed_mode_shapes rail.mesh.h5 rail.modes.h5 out.vtu "
                 "[wheelset.mesh.h5 wheelset.modes.h5]\n";
    return 2;
  }
  const auto coordinates = [](const char* modes) {
    return Eigen::VectorXcd::Random(modal::stored_mode_count(modes)).eval();
  };
  const solver::TrackPlacement p = solver::track_placement(solver::synthetic::centred_state());
  std::vector<modal::PlacedBody> bodies = {
      {"left rail", argv[1], argv[2], coordinates(argv[2]), p.left_rail},
      {"right rail", argv[1], argv[2], coordinates(argv[2]), p.right_rail}};
  if (argc == 6) bodies.push_back({"wheelset", argv[4], argv[5], coordinates(argv[5]), p.wheelset});
  const auto start = std::chrono::steady_clock::now();
  modal::write_placed_mode_shapes(bodies, {0.0, 2.0 * 3.14159 * 2100.0}, "bench", argv[3]);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM", 0) == 0) std::cout << line << "\n";
  std::cout << bodies.size() << " bodies, " << bodies.front().coordinates.size() << " rail modes: " << seconds
            << " s\n";
}
