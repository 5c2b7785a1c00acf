// HDF5 record: what is written reads back exactly, per session group, in flush batches.

#include <filesystem>

#include <H5Cpp.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "server/recorder.hpp"
#include "support/frames.hpp"

namespace wavebroker::server {
namespace {

using namespace testing_support;

std::vector<double> read_doubles(const H5::H5File& f, const std::string& path) {
  H5::DataSet ds = f.openDataSet(path);
  const auto n = ds.getSpace().getSimpleExtentNpoints();
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

std::string temp_file(const char* name) {
  return (std::filesystem::temp_directory_path() /
          (std::string(name) + "_" + std::to_string(::getpid()) + ".h5")).string();
}

TEST(Recorder, StepsReadBackExactly) {
  const std::string path = temp_file("wb_recorder");
  protocol::Scene scene = flume();
  scene.two_way_x = {1.0, 1.5, 2.0};
  {
    Recorder rec(path);
    SessionRecord& r = rec.open_session(7, hello(scene), airy());
    for (std::uint64_t k = 0; k < 300; ++k) {
      protocol::StepRequest req{k, 0.01 * k, 0.01, {0.001 * k, -0.001 * k}, {1.0 * k, 2.0 * k, 3.0 * k}};
      protocol::StepReply rep;
      rep.step = k;
      rep.flags = k % 2;
      rep.values = {0.01 * (k + 1), 0.5 * k, std::vector<double>(scene.inlet.z.size(), 0.1 * k),
                    std::vector<double>(scene.outlet.z.size(), -0.1 * k), {0.2 * k, 0.3 * k}};
      r.add_step(req, rep, 0.0);
      if (k == 100) rec.flush();  // batches of different sizes
    }
    r.add_event(3.0, "swap");
    rec.close_session(7);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  const auto t = read_doubles(f, "/session_000007/t");
  ASSERT_EQ(t.size(), 300u);
  EXPECT_EQ(t[123], 0.01 * 123);
  const auto u_in = read_doubles(f, "/session_000007/u_in");
  ASSERT_EQ(u_in.size(), 300 * scene.inlet.z.size());
  EXPECT_EQ(u_in[250 * scene.inlet.z.size() + 5], 0.1 * 250);
  const auto two_way = read_doubles(f, "/session_000007/eta_two_way");
  ASSERT_EQ(two_way.size(), 900u);
  EXPECT_EQ(two_way[3 * 299 + 2], 3.0 * 299);
  const auto z = read_doubles(f, "/session_000007/inlet_z");
  EXPECT_EQ(z, scene.inlet.z);
  H5::DataSet events = f.openDataSet("/session_000007/events");
  EXPECT_EQ(events.getSpace().getSimpleExtentNpoints(), 1);
  std::filesystem::remove(path);
}

std::string units_of(const H5::H5File& f, const std::string& path) {
  H5::DataSet ds = f.openDataSet(path);
  H5::Attribute a = ds.openAttribute("units");
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

// Every dataset carries SI units (docs/recording.md), and the gauges carry the protocol's names.
TEST(Recorder, GaugeNamesAndUnitsAreRecorded) {
  const std::string path = temp_file("wb_recorder_units");
  protocol::Scene scene = flume();
  scene.gauge_x = {0.08, 2.32, 1.0, 1.5};
  scene.two_way_x = {1.0, 2.0};
  {
    Recorder rec(path);
    SessionRecord& r = rec.open_session(1, hello(scene), airy());
    r.open_absorption(4.95);
    r.open_checks(1.2, 0.02);
    protocol::StepReply rep;
    rep.values = {0.01, 0.0, std::vector<double>(scene.inlet.z.size(), 0.0),
                  std::vector<double>(scene.outlet.z.size(), 0.0), std::vector<double>(4, 0.0)};
    r.add_step({0, 0.0, 0.01, std::vector<double>(4, 0.0), {0.0, 0.0}}, rep, 0.0);
    rec.close_session(1);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  const std::string g = "/session_000001/";
  const std::pair<const char*, const char*> expected[] = {
      {"step", "1"}, {"flags", "1"}, {"t", "s"}, {"dt", "s"}, {"t_end", "s"}, {"wall_time", "s"},
      {"eta_in", "m"}, {"eta_gauge", "m"}, {"eta_target", "m"}, {"eta_two_way", "m"},
      {"u_in", "m/s"}, {"u_out", "m/s"}, {"du_in", "m/s"}, {"du_out", "m/s"}, {"inlet_z", "m"},
      {"outlet_z", "m"}, {"gauge_x", "m"}, {"two_way_x", "m"}, {"events", ""}, {"hello", ""},
      {"checks/t_begin", "s"}, {"checks/t_end", "s"}, {"checks/reflection_in", "1"},
      {"checks/samples", "1"}, {"checks/non_finite", "1"}, {"checks/rms_error", "m"},
      {"checks/max_error", "m"}, {"checks/mean_error", "m"}, {"checks/rms_target", "m"},
      {"checks/H_measured", "m"}, {"checks/H_target", "m"}, {"checks/k_d", "1"}};
  for (const auto& [name, unit] : expected) EXPECT_EQ(units_of(f, g + name), unit) << name;
  // ... and no dataset of the group goes without.
  std::size_t datasets = 0;
  for (const std::string& group : {g, g + "checks/"}) {
    H5::Group grp = f.openGroup(group);
    for (hsize_t i = 0; i < grp.getNumObjs(); ++i) {
      if (grp.getObjTypeByIdx(i) != H5G_DATASET) continue;
      ++datasets;
      EXPECT_TRUE(grp.openDataSet(grp.getObjnameByIdx(i)).attrExists("units")) << grp.getObjnameByIdx(i);
    }
  }
  EXPECT_EQ(datasets, std::size(expected));
  H5::Attribute names = f.openDataSet(g + "gauge_x").openAttribute("names");
  std::vector<char*> text(4);
  H5::StrType str(H5::PredType::C_S1, H5T_VARIABLE);
  names.read(str, text.data());
  EXPECT_EQ(std::vector<std::string>(text.begin(), text.end()),
            (std::vector<std::string>{"WG_in", "WG_out", "G1", "G2"}));
  H5Dvlen_reclaim(str.getId(), names.getSpace().getId(), H5P_DEFAULT, text.data());
  std::filesystem::remove(path);
}

TEST(Recorder, OneGaugeStillGivesAMatrixAndScalarsAreVectors) {
  const std::string path = temp_file("wb_recorder_shape");
  protocol::Scene scene = flume();
  scene.gauge_x = {1.0};
  {
    Recorder rec(path);
    SessionRecord& r = rec.open_session(1, hello(scene), airy());
    protocol::StepReply rep;
    rep.values = {0.01, 0.0, std::vector<double>(scene.inlet.z.size(), 0.0),
                  std::vector<double>(scene.outlet.z.size(), 0.0), {0.0}};
    r.add_step({0, 0.0, 0.01, {0.0}, {}}, rep, 0.0);
    rec.close_session(1);
  }
  H5::H5File f(path, H5F_ACC_RDONLY);
  EXPECT_EQ(f.openDataSet("/session_000001/eta_gauge").getSpace().getSimpleExtentNdims(), 2);
  EXPECT_EQ(f.openDataSet("/session_000001/t").getSpace().getSimpleExtentNdims(), 1);
  std::filesystem::remove(path);
}

TEST(Recorder, UnwritablePathIsAClearError) {
  EXPECT_THROW(Recorder("/nonexistent-dir/x.h5"), InputError);
}

}  // namespace
}  // namespace wavebroker::server
