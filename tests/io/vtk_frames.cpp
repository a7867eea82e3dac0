// Writes a few ParaView frames of the pour case (ASCII and binary, with contacts) into the folder
// given on the command line, with the reference values read_vtk.py checks them against:
//   <dir>/{ascii,binary}/...            the VtkSeries output
//   <dir>/particles_NNNNNN.csv          the grains of frame N (write_particles_csv)
//   <dir>/frames.csv                    frame, time [s], step, contacts (touching pairs)
//   <dir>/walls.csv                     index, name, kind
//   <dir>/{empty,empty_binary}/...      one frame of a simulation with no grains and no walls
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "granum/io/particle_io.hpp"
#include "granum/io/vtk_writer.hpp"
#include "io_case.hpp"

using namespace granum;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  try {
    sim::Simulation s = test::pour_case_empty(true);
    test::add_pour_grains(s);
    io::VtkSeries ascii(dir / "ascii", {.contacts = true, .binary = false});
    io::VtkSeries binary(dir / "binary", {.contacts = true, .binary = true});
    std::ofstream frames(dir / "frames.csv");
    frames << "frame,time,step,contacts\n";
    frames.precision(17);
    const int steps[] = {0, 1500, 2000};
    for (int f = 0; f < 3; ++f) {
      test::run_servo(s, steps[f]);
      if (f == 1) s.remove_particles({3, 77, 150});  // the count changes between frames
      if (f == 0) s.compute_forces();
      ascii.write_frame(s);
      binary.write_frame(s);
      char name[64];
      std::snprintf(name, sizeof name, "particles_%06d.csv", f);
      io::write_particles_csv(dir / name, s);
      frames << f << ',' << s.time() << ',' << s.step_count() << ',' << s.contact_count() << '\n';
    }
    {  // no grains, no walls: the files must still be valid
      sim::Simulation e = test::pour_case_empty();
      e.walls().clear();
      io::VtkSeries empty(dir / "empty", {.contacts = true, .binary = false});
      empty.write_frame(e);
      io::VtkSeries empty_bin(dir / "empty_binary", {.contacts = true, .binary = true});
      empty_bin.write_frame(e);
    }
    std::ofstream walls(dir / "walls.csv");
    walls << "index,name,kind\n";
    const char* kinds[] = {"plane", "disk", "cylinder"};
    for (std::size_t w = 0; w < s.walls().size(); ++w)
      walls << w << ',' << s.walls()[w].name << ',' << kinds[static_cast<int>(s.walls()[w].kind)] << '\n';
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vtk_frames: %s\n", e.what());
    return 1;
  }
  return 0;
}
