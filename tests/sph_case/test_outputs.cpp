// Measurements and output files of the stand-alone runner: gauges (sph/gauges.hpp), the elastic
// energy of the Tait fluid, the VTK series and the CSV/HDF5 tables.

#include <H5Cpp.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "sph_client/case/geometry.hpp"
#include "sph_client/case/table_output.hpp"
#include "sph_client/case/vtk_writer.hpp"
#include "sph_client/sph/gauges.hpp"

namespace wavebroker::sph {
namespace {

constexpr double kDp = 0.01, kG = 9.81;

// Still water 0.5 m wide, 0.3 m deep, hydrostatic density, no walls.
Geometry2 still_water(double c0 = 20.0) {
  GeometrySpec2 g;
  g.dp = kDp;
  Shape2 b;
  b.kind = Shape2::Kind::box;
  b.lower = Vec<2>(0, 0);
  b.upper = Vec<2>(0.5, 0.3);
  b.where = "test";
  g.fluid = {b};
  g.eos.c0 = c0;
  return fill_geometry(g);
}

TEST(Gauges, SurfaceElevationOfStillWaterIsItsTopWithinAThirdOfDp) {
  const Geometry2 w = still_water();
  for (double h_over_dp : {1.414, 2.0}) {
    const double z = surface_elevation<2>(w.particles, Vec<2>(0.25, 0), -0.1, 0.6, h_over_dp * kDp,
                                          kDp, 1000.0 * kDp * kDp);
    // The lattice's fluid ends at 0.3 m (top row centres at 0.295). Measured: 0.30175 (h/dp
    // 1.414), 0.30261 (h/dp 2): the mass threshold sits 0.18-0.26 dp above the fluid's edge,
    // a bias that a gauge reading relative to its still-water value removes.
    EXPECT_NEAR(z, 0.3, 0.3 * kDp) << "h/dp = " << h_over_dp;
    EXPECT_GT(z, 0.3);
  }
  // A droplet high above the surface does not move the reading (the first drop below the
  // threshold going up counts), and a line with no fluid reads NaN.
  Particles<2> P = w.particles;
  P.add(Vec<2>(0.25, 0.5), Vec<2>::Zero(), 1000.0, 1000.0 * kDp * kDp, ParticleKind::fluid);
  EXPECT_EQ(surface_elevation<2>(P, Vec<2>(0.25, 0), -0.1, 0.6, 0.02, kDp, 0.1),
            surface_elevation<2>(w.particles, Vec<2>(0.25, 0), -0.1, 0.6, 0.02, kDp, 0.1));
  EXPECT_TRUE(std::isnan(surface_elevation<2>(w.particles, Vec<2>(2.0, 0), 0, 0.6, 0.02, kDp, 0.1)));
}

TEST(Gauges, ShepardSamplesReproduceUniformVelocityAndHydrostaticPressure) {
  Geometry2 w = still_water();
  for (auto& v : w.particles.vel) v = Vec<2>(0.3, -0.1);
  TaitEos eos;
  eos.c0 = 20.0;
  const auto s = point_sample<2>(w.particles, eos, 2 * kDp, Vec<2>(0.2, 0.15));
  EXPECT_NEAR(s.v[0], 0.3, 1e-12);
  EXPECT_NEAR(s.v[1], -0.1, 1e-12);
  EXPECT_NEAR(s.kernel_sum, 1.0, 0.01);
  EXPECT_NEAR(s.p, 1000.0 * kG * 0.15, 1e-3 * 1000.0 * kG * 0.15);
  EXPECT_TRUE(std::isnan(point_sample<2>(w.particles, eos, 2 * kDp, Vec<2>(3, 3)).p));
  EXPECT_NEAR(fluid_front<2>(w.particles), 0.495, 1e-12);
  EXPECT_NEAR(fluid_front<2>(w.particles, 0.1), 0.495, 1e-12);
  EXPECT_TRUE(std::isnan(fluid_front<2>(w.particles, -1.0)));
}

TEST(Gauges, ElasticEnergyIsTheIntegralOfPOverRhoSquared) {
  TaitEos eos;
  eos.c0 = 30.0;
  EXPECT_EQ(tait_elastic_energy(eos, eos.rho0), 0.0);
  for (double rho : {980.0, 1000.5, 1013.0, 1040.0}) {
    // Simpson's rule on p(r)/r^2 from rho0 to rho, 2000 panels.
    const int n = 2000;
    const double a = eos.rho0, h = (rho - a) / n;
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double r = a + k * h, f = eos.pressure(r) / (r * r);
      sum += (k == 0 || k == n ? 1.0 : (k % 2 ? 4.0 : 2.0)) * f;
    }
    const double integral = sum * h / 3.0;
    EXPECT_NEAR(tait_elastic_energy(eos, rho), integral, 1e-9 * std::abs(integral) + 1e-12) << rho;
    EXPECT_GT(tait_elastic_energy(eos, rho), 0.0);
  }
}

TEST(Outputs, VtkSnapshotIsConsistentAndTheCollectionListsIt) {
  const std::string dir = testing::TempDir() + "vtk_test";
  std::filesystem::create_directories(dir);
  Particles<2> P;
  P.add(Vec<2>(0.1, 0.2), Vec<2>(1.0, -2.0), 1001.0, 0.1, ParticleKind::fluid);
  P.add(Vec<2>(0.3, 0.4), Vec<2>(0.0, 0.0), 1000.0, 0.1, ParticleKind::wall);
  TaitEos eos;
  eos.c0 = 10.0;
  VtkSeriesWriter vtk(dir, "particles");
  vtk.write<2>(P, eos, 0.0);
  const std::string path = vtk.write<2>(P, eos, 0.125);
  EXPECT_EQ(vtk.snapshots(), 2u);

  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_NE(text.find(">0.125</DataArray>"), std::string::npos);
  // Appended data: walk the blocks in declaration order; each offset is the previous end.
  const std::size_t data = text.find("encoding=\"raw\">\n   _") + std::strlen("encoding=\"raw\">\n   _");
  std::vector<std::uint64_t> offsets;
  for (std::size_t at = text.find("offset=\""); at != std::string::npos; at = text.find("offset=\"", at + 1)) {
    offsets.push_back(std::stoull(text.substr(at + 8)));
  }
  ASSERT_EQ(offsets.size(), 9u);  // 5 point data + points + 3 cell arrays
  std::uint64_t end = 0;
  for (std::uint64_t off : offsets) {
    EXPECT_EQ(off, end);
    std::uint64_t n;
    std::memcpy(&n, text.data() + data + off, 8);
    end = off + 8 + n;
  }
  EXPECT_EQ(text.substr(data + end, 17), "\n  </AppendedData");
  // Points (offset 5) are (x, 0, z); velocity (offset 0) is (u, 0, w).
  double pts[6], vel[6];
  std::memcpy(pts, text.data() + data + offsets[5] + 8, sizeof pts);
  std::memcpy(vel, text.data() + data + offsets[0] + 8, sizeof vel);
  EXPECT_EQ(pts[0], 0.1);
  EXPECT_EQ(pts[1], 0.0);
  EXPECT_EQ(pts[2], 0.2);
  EXPECT_EQ(pts[5], 0.4);
  EXPECT_EQ(vel[2], -2.0);

  std::ifstream pvd(vtk.collection_path());
  std::stringstream s;
  s << pvd.rdbuf();
  EXPECT_NE(s.str().find("timestep=\"0.125\" group=\"\" part=\"0\" file=\"particles_00001.vtu\""),
            std::string::npos) << s.str();
  std::filesystem::remove_all(dir);
}

TEST(Outputs, TableGoesToCsvLineByLineAndToHdf5) {
  const std::string dir = testing::TempDir() + "table_test";
  std::filesystem::create_directories(dir);
  TableOutput t(dir + "/g.csv", {{"t", "s"}, {"a", "m"}});
  t.append({0.0, 1.5});
  t.append({0.5, std::nan("")});
  {
    std::ifstream in(dir + "/g.csv");  // readable before the table is closed: flushed rows
    std::stringstream s;
    s << in.rdbuf();
    EXPECT_EQ(s.str(), "t [s],a [m]\n0,1.5\n0.5,nan\n");
  }
  t.write_hdf5(dir + "/r.h5", "gauges", true);
  H5::H5File f(dir + "/r.h5", H5F_ACC_RDONLY);
  H5::DataSet ds = f.openDataSet("gauges");
  hsize_t dims[2];
  ds.getSpace().getSimpleExtentDims(dims);
  EXPECT_EQ(dims[0], 2u);
  EXPECT_EQ(dims[1], 2u);
  double v[4];
  ds.read(v, H5::PredType::NATIVE_DOUBLE);
  EXPECT_EQ(v[1], 1.5);
  EXPECT_TRUE(std::isnan(v[3]));
  std::string cols;
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  ds.openAttribute("columns").read(type, cols);
  EXPECT_EQ(cols, "t,a");
  std::string units;
  ds.openAttribute("units").read(type, units);
  EXPECT_EQ(units, "s,m");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace wavebroker::sph
