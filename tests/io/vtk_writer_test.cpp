// VtkSeries bookkeeping: frame numbering, .pvd contents, restart history, options. The files'
// contents are read back by VTK itself in read_vtk.py (ctest io_vtk_read).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "granum/io/vtk_writer.hpp"
#include "io_case.hpp"

using namespace granum;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto k = s.find(what); k != std::string::npos; k = s.find(what, k + 1)) ++n;
  return n;
}

class Vtk : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fs::temp_directory_path() / ("granum_vtk_" + std::to_string(::getpid())); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Vtk, FramesAreNumberedAndIndexed) {
  sim::Simulation s = test::pour_case_empty();
  test::add_pour_grains(s, 50);
  io::VtkSeries v(dir_, {});
  for (int k = 0; k < 3; ++k) {
    v.write_frame(s);
    s.run(10);
  }
  EXPECT_EQ(v.frames(), 3);
  for (const char* f :
       {"particles_000000.vtu", "particles_000002.vtu", "walls_000002.vtp", "particles.pvd", "walls.pvd"})
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  EXPECT_FALSE(fs::exists(dir_ / "contacts_000000.vtp"));  // contacts are off by default
  EXPECT_FALSE(fs::exists(dir_ / "contacts.pvd"));
  const std::string pvd = slurp(dir_ / "particles.pvd");
  EXPECT_EQ(count(pvd, "<DataSet "), 3u);
  EXPECT_NE(pvd.find("file=\"particles_000002.vtu\""), std::string::npos);
  EXPECT_NE(pvd.find("timestep=\"0\""), std::string::npos) << pvd;
  const std::string vtu = slurp(dir_ / "particles_000000.vtu");
  EXPECT_NE(vtu.find("NumberOfPoints=\"50\""), std::string::npos);
  EXPECT_EQ(count(vtu, "format=\"appended\""), 0u);
  // no temporary files are left behind
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(Vtk, RestartContinuesTheSeries) {
  sim::Simulation s = test::pour_case_empty();
  test::add_pour_grains(s, 20);
  std::vector<double> times;
  {
    io::VtkSeries v(dir_, {.contacts = true, .binary = true});
    v.write_frame(s);
    s.run(5);
    v.write_frame(s);
    times = v.times();
  }
  io::VtkSeries again(dir_, {.contacts = true, .binary = true});
  again.set_history(times);
  s.run(5);
  again.write_frame(s);
  EXPECT_EQ(again.frames(), 3);
  EXPECT_TRUE(fs::exists(dir_ / "particles_000002.vtu"));
  EXPECT_TRUE(fs::exists(dir_ / "contacts_000002.vtp"));
  EXPECT_EQ(count(slurp(dir_ / "particles.pvd"), "<DataSet "), 3u);
  EXPECT_EQ(count(slurp(dir_ / "contacts.pvd"), "<DataSet "), 3u);
  const std::string vtu = slurp(dir_ / "particles_000002.vtu");
  EXPECT_NE(vtu.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_EQ(count(vtu, "format=\"ascii\""), 0u);
}

TEST_F(Vtk, UnwritableFolderThrows) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THROW(io::VtkSeries(dir_ / "file" / "sub", {}), std::runtime_error);
}

}  // namespace
