// Replay of measured data: the reader (delimiters, headers, problems reported with their line,
// resampling, HDF5), the linear transfer of a record (exact for an Airy wave, measured on the
// CIEMito flume data) and the paddle mode.
//
// The flume data are read from ../shared/data (never copied into the repository): the path comes
// from the compile definition WAVEBROKER_SHARED_DATA, else the environment variable of that name;
// without it the data tests are skipped.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <H5Cpp.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/input_error.hpp"
#include "common/json_fields.hpp"
#include "wave_theory/dispersion.hpp"
#include "wave_sources/linear_wave.hpp"
#include "wave_sources/replay_wave.hpp"
#include "wave_sources/validity.hpp"
#include "wave_theory/time_series.hpp"

namespace wavebroker::waves {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// A fresh folder per test under the system temp dir, removed afterwards.
class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("wb_replay_" + std::string(info->test_suite_name()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

SeriesColumns cols(ColumnRef time, ColumnRef value) {
  SeriesColumns c;
  c.time = std::move(time);
  c.value = std::move(value);
  return c;
}

// ---------------------------------------------------------------------------------------------
// Reader

using TimeSeriesReader = TempDir;

TEST_F(TimeSeriesReader, CommaWithHeaderByName) {
  const auto path = write("a.csv", "time,eta,p\n0,0.5,9\n0.1,0.25,9\n0.2,-0.5,9\n");
  TextLayout layout;
  const auto s = read_text_series(path, cols(std::string("time"), std::string("eta")), &layout);
  EXPECT_TRUE(layout.header);
  EXPECT_EQ(layout.delimiter, TextLayout::Delimiter::comma);
  EXPECT_EQ(s.t, (std::vector<double>{0.0, 0.1, 0.2}));
  EXPECT_EQ(s.v, (std::vector<double>{0.5, 0.25, -0.5}));
  EXPECT_TRUE(s.problems.empty());
}

TEST_F(TimeSeriesReader, SemicolonWithoutHeaderAndDecimalComma) {
  const auto path = write("b.csv", "0;1,5\n0,5;2,25\n1;3\n");
  TextLayout layout;
  const auto s = read_text_series(path, cols(std::size_t{0}, std::size_t{1}), &layout);
  EXPECT_FALSE(layout.header);
  EXPECT_EQ(layout.delimiter, TextLayout::Delimiter::semicolon);
  EXPECT_TRUE(layout.decimal_comma);
  EXPECT_EQ(s.t, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_EQ(s.v, (std::vector<double>{1.5, 2.25, 3.0}));
}

TEST_F(TimeSeriesReader, TabWithEmptyCellReportsItsLine) {
  // Line 1 header, line 2 comment, data from line 3; the empty cell is on line 5.
  const auto path = write("c.tsv", "t\teta\n# comment\n0\t1\n1\t2\n2\t\n3\t4\n");
  TextLayout layout;
  const auto s = read_text_series(path, cols(std::size_t{0}, std::string("eta")), &layout);
  EXPECT_EQ(layout.delimiter, TextLayout::Delimiter::tab);
  ASSERT_EQ(s.problems.missing_cells.size(), 1u);
  EXPECT_EQ(s.problems.missing_cells[0].line, 5u);
  EXPECT_EQ(s.problems.missing_cells[0].t, 2.0);
  EXPECT_EQ(s.t, (std::vector<double>{0.0, 1.0, 3.0}));
  EXPECT_TRUE(s.problems.gaps.empty());  // the time stamps are regular: a missing cell, no gap
}

TEST_F(TimeSeriesReader, WhitespaceHeaderOverTabData) {
  // CIEMito's layout: a blank-separated header over tab-separated data, with leading blanks.
  const auto path =
      write("d.txt", "time_EXP PISTON_MOTION WG1_EXP\n 0\t0.1\t0.2\n 0.025\t0.3\t0.4\n");
  TextLayout layout;
  const auto s =
      read_text_series(path, cols(std::string("time_EXP"), std::string("WG1_EXP")), &layout);
  EXPECT_TRUE(layout.header);
  EXPECT_EQ(layout.names, (std::vector<std::string>{"time_EXP", "PISTON_MOTION", "WG1_EXP"}));
  EXPECT_EQ(s.v, (std::vector<double>{0.2, 0.4}));
}

TEST_F(TimeSeriesReader, WhitespaceNoHeaderScaleAndOffset) {
  const auto path = write("e.dat", "  0   10\n  100 20\n 200  NaN\n 300 -30\n");
  SeriesColumns c = cols(std::size_t{0}, std::size_t{1});
  c.scale = 0.01;       // cm -> m
  c.time_scale = 1e-3;  // ms -> s
  c.time_offset = 5.0;  // [s]
  const auto s = read_text_series(path, c);
  EXPECT_EQ(s.t.size(), 3u);
  EXPECT_DOUBLE_EQ(s.t[1], 5.1);
  EXPECT_DOUBLE_EQ(s.v[2], -0.3);
  ASSERT_EQ(s.problems.missing_cells.size(), 1u);
  EXPECT_EQ(s.problems.missing_cells[0].line, 3u);
  EXPECT_EQ(s.problems.missing_cells[0].text, "NaN");
  EXPECT_THAT(s.problems.summary(), HasSubstr("line 3 t=5.2 s)"));
}

TEST_F(TimeSeriesReader, DecreasingTimeIsRefusedWithItsLine) {
  const auto path = write("f.csv", "t,eta\n0,0\n0.1,0\n0.05,0\n0.2,0\n");
  EXPECT_THAT(error_of([&] { read_text_series(path, cols(std::size_t{0}, std::size_t{1})); }),
              HasSubstr("f.csv:4: time 0.05 s is earlier than the 0.1 s before it"));
}

TEST_F(TimeSeriesReader, RepeatedTimeIsDroppedAndReported) {
  const auto path = write("g.csv", "0,1\n1,2\n1,2\n2,3\n");
  const auto s = read_text_series(path, cols(std::size_t{0}, std::size_t{1}));
  ASSERT_EQ(s.problems.repeated_times.size(), 1u);
  EXPECT_EQ(s.problems.repeated_times[0].line, 3u);
  EXPECT_EQ(s.t, (std::vector<double>{0.0, 1.0, 2.0}));
}

TEST_F(TimeSeriesReader, GapIsReportedWithItsTimes) {
  // Steps 0.1 s, then 0.4 s between 0.3 and 0.7 (> 1.5 x the median 0.1 s).
  const auto path = write("h.csv", "0,0\n0.1,0\n0.2,0\n0.3,0\n0.7,0\n0.8,0\n0.9,0\n");
  const auto s = read_text_series(path, cols(std::size_t{0}, std::size_t{1}));
  ASSERT_EQ(s.problems.gaps.size(), 1u);
  EXPECT_DOUBLE_EQ(s.problems.gaps[0].t_before, 0.3);
  EXPECT_DOUBLE_EQ(s.problems.gaps[0].t_after, 0.7);
  EXPECT_EQ(s.problems.gaps[0].line, 5u);
  EXPECT_THAT(s.problems.summary(), HasSubstr("line 5 0.3-0.7 s"));
}

TEST_F(TimeSeriesReader, BadInputNamesFileLineAndColumns) {
  const auto a = write("i.csv", "t,eta\n0,1\n1,abc\n");
  EXPECT_THAT(error_of([&] { read_text_series(a, cols(std::size_t{0}, std::size_t{1})); }),
              HasSubstr("i.csv:3: column 1 holds \"abc\", which is not a number"));
  EXPECT_THAT(error_of([&] { read_text_series(a, cols(std::size_t{0}, std::string("WG9"))); }),
              HasSubstr("no signal column named \"WG9\" among the header's 2 names"));
  EXPECT_THAT(error_of([&] { read_text_series(a, cols(std::size_t{0}, std::size_t{4})); }),
              HasSubstr("signal column 4 does not exist"));
  const auto b = write("j.csv", "0,1\n,2\n");
  EXPECT_THAT(error_of([&] { read_text_series(b, cols(std::size_t{0}, std::size_t{1})); }),
              HasSubstr("j.csv:2: the time cell (column 0) is empty"));
  EXPECT_THAT(error_of([&] { read_text_series(b, cols(std::size_t{0}, std::string("eta"))); }),
              HasSubstr("no header row"));
  EXPECT_THAT(error_of([&] { read_text_series((dir_ / "none.csv").string(), {}); }),
              HasSubstr("none.csv: cannot open"));
}

TEST_F(TimeSeriesReader, ResamplingIsExactForLinearData) {
  // eta = 0.3 - 2 t on irregular times: linear interpolation reproduces it to round-off.
  std::string text;
  for (double t : {0.0, 0.013, 0.02, 0.041, 0.05, 0.077, 0.09, 0.1}) {
    text += std::to_string(t) + "," + std::to_string(0.3 - 2.0 * t) + "\n";
  }
  const auto s = read_text_series(write("k.csv", text), cols(std::size_t{0}, std::size_t{1}));
  const auto r = resample_uniform(s, 0.01);
  ASSERT_EQ(r.v.size(), 11u);  // 0, 0.01, ..., 0.1
  for (std::size_t i = 0; i < r.v.size(); ++i) {
    EXPECT_NEAR(r.v[i], 0.3 - 2.0 * (0.01 * static_cast<double>(i)), 1e-14) << i;
  }
}

TEST_F(TimeSeriesReader, Hdf5TableAndSeparateDatasetsRoundTrip) {
  const std::string path = (dir_ / "gauges.h5").string();
  const double nan = std::nan("");
  {
    H5::H5File file(path, H5F_ACC_TRUNC);
    const double table[4][3] = {
        {0.0, 1.0, 10.0}, {0.5, 2.0, nan}, {1.0, 3.0, 30.0}, {1.5, 4.0, 40.0}};
    const hsize_t dims2[2] = {4, 3};
    file.createDataSet("table", H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims2))
        .write(table, H5::PredType::NATIVE_DOUBLE);
    const float time[4] = {0.0f, 0.25f, 0.5f, 0.75f};
    const float eta[4] = {0.01f, 0.02f, 0.03f, 0.04f};
    const hsize_t dims1[1] = {4};
    file.createDataSet("time", H5::PredType::NATIVE_FLOAT, H5::DataSpace(1, dims1))
        .write(time, H5::PredType::NATIVE_FLOAT);
    file.createDataSet("eta", H5::PredType::NATIVE_FLOAT, H5::DataSpace(1, dims1))
        .write(eta, H5::PredType::NATIVE_FLOAT);
  }
  EXPECT_TRUE(looks_like_hdf5(path));
  const auto a = read_hdf5_series(path, {"table", ""}, cols(std::size_t{0}, std::size_t{2}));
  EXPECT_EQ(a.t, (std::vector<double>{0.0, 1.0, 1.5}));
  EXPECT_EQ(a.v, (std::vector<double>{10.0, 30.0, 40.0}));
  ASSERT_EQ(a.problems.missing_cells.size(), 1u);
  EXPECT_EQ(a.problems.missing_cells[0].line, 1u);  // 0-based row
  const auto b = read_hdf5_series(path, {"eta", "time"}, cols(std::size_t{0}, std::size_t{0}));
  EXPECT_EQ(b.t, (std::vector<double>{0.0, 0.25, 0.5, 0.75}));
  EXPECT_DOUBLE_EQ(b.v[2], static_cast<double>(0.03f));
  EXPECT_THAT(error_of([&] {
                read_hdf5_series(path, {"wg7", ""}, {});
              }),
              HasSubstr("gauges.h5: dataset \"wg7\" does not exist"));
  EXPECT_THAT(error_of([&] {
                read_hdf5_series(path, {"table", ""}, cols(std::size_t{0}, std::string("eta")));
              }),
              HasSubstr("choose the signal column by 0-based index"));
  EXPECT_THAT(error_of([&] {
                read_hdf5_series(path, {"eta", ""}, cols(std::size_t{0}, std::size_t{0}));
              }),
              HasSubstr("time_dataset must name"));
  EXPECT_THAT(error_of([&] {
                read_hdf5_series(write("x.h5", "not hdf5"), {"eta", ""}, {});
              }),
              HasSubstr("x.h5: cannot open as an HDF5 file"));
}

// ---------------------------------------------------------------------------------------------
// Linear transfer, synthetic

constexpr double kG = 9.81;  // [m/s^2]

/// A small Airy wave (H = 0.02 m, T = 1.2 s, d = 0.4 m: H/d = 0.05, ka = 0.03) sampled at x_g.
LinearWaveParams small_airy() {
  LinearWaveParams p;
  p.H = 0.02;
  p.T = 1.2;
  p.depth = 0.4;
  p.g = kG;
  p.phase = 0.3;
  return p;
}

TimeSeries sample_at(const WaveSource& w, double x, double t0, double t1, double dt) {
  TimeSeries s;
  for (double t = t0; t <= t1 + 1e-9; t += dt) {
    s.t.push_back(t);
    s.v.push_back(w.eta(x, t));
  }
  return s;
}

struct Window {
  double from, to;  // [s]
};

/// max |a - b| over samples every 0.01 s in the window.
double max_difference(const auto& a, const auto& b, Window win) {
  double worst = 0.0;
  for (double t = win.from; t <= win.to; t += 0.01) worst = std::max(worst, std::abs(a(t) - b(t)));
  return worst;
}

TEST(ReplayWave, ReconstructsAnAiryWaveSevenTenthsOfAWavelengthAway) {
  const LinearWave airy(small_airy());
  const double x_g = 1.0, L = airy.wavelength(), x = x_g + 0.7 * L;  // L = 1.958 m
  // 40 s at 50 Hz, an Airy wave that does not fit the record a whole number of times (33.3 T).
  ReplayParams p;
  p.depth = 0.4;
  p.g = kG;
  p.x_gauge = x_g;
  const ReplayWave replay(sample_at(airy, x_g, 0.0, 40.0, 0.02), p);
  // Away from the ends: the taper (default 1/f_peak = 1.2 s), the ends' shift by the group delay
  // 0.7 L / c_g = 1.9 s, and the ringing of the truncated record's spectrum cut at f_min and f_max
  // (Gibbs), which decays like 1/(time from the end): 8 s .. 32 s.
  const Window inside{8.0, 32.0};
  const double a = 0.01;  // [m]
  const double err_eta = max_difference([&](double t) { return replay.eta(x, t); },
                                        [&](double t) { return airy.eta(x, t); }, inside);
  // Measured 5.1e-5 m (0.51 % of a; 0.45 % already at x_g itself: it is the band cut, not the
  // transfer). Over 5 .. 35 s it is 1.3 %.
  EXPECT_LT(err_eta / a, 1e-2) << "max |eta - eta_airy| = " << err_eta << " m";
  // At the bed the stretched and the unstretched profiles coincide: u there is pure transfer.
  const double d = 0.4;
  const double err_u = max_difference([&](double t) { return replay.u(x, -d, t); },
                                      [&](double t) { return airy.u(x, -d, t); }, inside);
  const double u_bed = a * 2 * std::numbers::pi / 1.2 / std::sinh(airy.wavenumber() * d);
  EXPECT_LT(err_u / u_bed, 1e-2) << "max |u_bed - u_airy| = " << err_u << " m/s";
  // At mid-depth the only further difference is Wheeler stretching, O(eta/d) = 2.5 % of w.
  const double err_w = max_difference([&](double t) { return replay.w(x, -0.2, t); },
                                      [&](double t) { return airy.w(x, -0.2, t); }, inside);
  const double w_mid = a * 2 * std::numbers::pi / 1.2 * std::sinh(airy.wavenumber() * 0.2) /
                       std::sinh(airy.wavenumber() * d);
  EXPECT_LT(err_w / w_mid, 0.04) << "max |w - w_airy| at z = -d/2: " << err_w << " m/s";
  ::testing::Test::RecordProperty("airy_eta_rel_error", std::to_string(err_eta / a));
  ::testing::Test::RecordProperty("airy_u_bed_rel_error", std::to_string(err_u / u_bed));
  ::testing::Test::RecordProperty("airy_w_mid_rel_error", std::to_string(err_w / w_mid));
  std::printf("[ airy ] 0.7 L transfer: max eta error %.3g of a, u(bed) %.3g, w(-d/2) %.3g\n",
              err_eta / a, err_u / u_bed, err_w / w_mid);
}

TEST(ReplayWave, TravelsTheOtherWayWithDirectionMinusOne) {
  LinearWaveParams back = small_airy();
  back.direction = -1;
  const LinearWave airy(back);
  ReplayParams p;
  p.depth = 0.4;
  p.g = kG;
  p.x_gauge = 2.0;
  p.direction = -1;
  const ReplayWave replay(sample_at(airy, 2.0, 0.0, 40.0, 0.02), p);
  const double err = max_difference([&](double t) { return replay.eta(0.9, t); },
                                    [&](double t) { return airy.eta(0.9, t); }, {8.0, 32.0});
  EXPECT_LT(err / 0.01, 1e-2);
  const double surface = replay.eta(2.0, 10.0);
  EXPECT_LT(replay.u(2.0, std::min(0.0, surface), 10.0) * surface, 0.0);  // crest carries u < 0
}

TEST(ReplayWave, ZeroOutsideTheRecordAndNoJumpAtItsEnds) {
  const LinearWave airy(small_airy());
  ReplayParams p;
  p.depth = 0.4;
  p.g = kG;
  p.x_gauge = 0.0;
  p.taper = 1.0;
  const ReplayWave replay(sample_at(airy, 0.0, 2.0, 22.0, 0.02), p);
  EXPECT_EQ(replay.t_start(), 2.0);
  EXPECT_NEAR(replay.t_end(), 22.0, 1e-9);
  for (double x : {0.0, 1.3}) {
    EXPECT_EQ(replay.eta(x, 1.99), 0.0);
    EXPECT_EQ(replay.u(x, -0.1, 1.99), 0.0);
    EXPECT_EQ(replay.eta(x, 22.01), 0.0);
    EXPECT_NEAR(replay.eta(x, 2.0), 0.0, 1e-15);
    EXPECT_NEAR(replay.eta(x, replay.t_end()), 0.0, 1e-15);
    // |d eta/dt| <= a omega + a pi / (2 T_tp) (wave plus envelope slope): no jump.
    const double bound = 0.01 * (2 * std::numbers::pi / 1.2 + std::numbers::pi / 2.0);
    const double dt = 1e-3;
    double worst = 0.0;
    for (double t = 1.5; t < 23.0; t += dt) {
      worst = std::max(worst, std::abs(replay.eta(x, t + dt) - replay.eta(x, t)) / dt);
    }
    EXPECT_LE(worst, 1.05 * bound) << "x = " << x;
  }
  EXPECT_TRUE(replay.ramping(2.5));
  EXPECT_FALSE(replay.ramping(3.5));
}

TEST(ReplayWave, ProfileMatchesPointwiseAndQueriesOutsideTheWaterThrow) {
  const LinearWave airy(small_airy());
  ReplayParams p;
  p.depth = 0.4;
  p.g = kG;
  p.x_gauge = 0.0;
  const ReplayWave replay(sample_at(airy, 0.0, 0.0, 20.0, 0.02), p);
  std::vector<double> z;
  for (double zi = -0.395; zi < 0.05; zi += 0.01) z.push_back(zi);
  for (double t : {5.0, 5.31, 7.77}) {
    std::vector<double> fast(z.size()), reference(z.size());
    const auto above = replay.u_profile(0.4, z, t, fast);
    EXPECT_EQ(above, replay.WaveSource::u_profile(0.4, z, t, reference));
    EXPECT_GT(above, 0u);
    for (std::size_t i = 0; i < z.size(); ++i) EXPECT_NEAR(fast[i], reference[i], 1e-15) << i;
  }
  const double crest = replay.eta(0.4, 5.0);
  EXPECT_THROW(replay.u(0.4, crest + 1e-3, 5.0), std::domain_error);
  EXPECT_THROW(replay.w(0.4, -0.401, 5.0), std::domain_error);
  std::vector<double> below{-0.41}, out(1);
  EXPECT_THROW(replay.u_profile(0.4, below, 5.0, out), std::domain_error);
}

TEST(ReplayWave, DefaultBandIsTheDeepWaterLimitAndNeverCutsThePeak) {
  // k d = pi at d = 0.31 m: omega^2 = g (pi/d) tanh(pi), f = 1.584 Hz (computed by hand).
  EXPECT_NEAR(ReplayWave::default_f_max(0.31, kG, 1.0, 20.0), 1.584, 1e-3);
  EXPECT_DOUBLE_EQ(ReplayWave::default_f_max(0.31, kG, 1.5, 20.0), 2.25);  // 1.5 f_peak
  EXPECT_DOUBLE_EQ(ReplayWave::default_f_max(0.31, kG, 1.0, 1.2), 1.2);    // Nyquist
}

// ---------------------------------------------------------------------------------------------
// Spec

using ReplaySpec = TempDir;

TEST_F(ReplaySpec, ARecordWithNaNCellsAndGapsIsWarnedAboutWithCountsAndFirstPlaces) {
  std::string text = "time,wg\n";
  const LinearWave airy(small_airy());
  for (int i = 0; i <= 1000; ++i) {
    if (i >= 400 && i < 410) continue;  // a gap of 0.22 s
    const double t = 0.02 * i;
    const bool nan = i == 100 || i == 700;
    text += std::to_string(t) + "," + (nan ? std::string("NaN") : std::to_string(100.0 * airy.eta(0.0, t))) + "\n";
  }
  const std::string file = write("wg.csv", text);
  const nlohmann::json spec = {
      {"kind", "replay"}, {"file", file}, {"column", "wg"}, {"scale", 0.01}, {"x_gauge", 0.0}};
  const auto d = make_replay(JsonFields(spec, "source"), 0.4, kG, {})->describe();
  EXPECT_EQ(d["problems"]["missing_cells"], 2);
  EXPECT_EQ(d["problems"]["gaps"], 1);
  const auto warnings = validity_warnings(d);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("the replayed record is not clean"));
  EXPECT_THAT(warnings[0], HasSubstr("2 missing/NaN cells, rows dropped (line 102 t=2 s; line 692 t=14 s)"));
  EXPECT_THAT(warnings[0], HasSubstr("1 gaps (step > 1.5 x median), bridged linearly (line 402 7.98-8.2 s)"));
}

TEST_F(ReplaySpec, BuildsFromAFileAndRejectsBadKeys) {
  std::string text = "time,wg\n";
  const LinearWave airy(small_airy());
  for (int i = 0; i <= 1000; ++i) {
    const double t = 0.02 * i;
    text += std::to_string(t) + "," + std::to_string(100.0 * airy.eta(0.0, t)) + "\n";  // [cm]
  }
  const std::string file = write("wg.csv", text);
  const nlohmann::json spec = {
      {"kind", "replay"}, {"file", file}, {"column", "wg"}, {"scale", 0.01}, {"x_gauge", 0.0}};
  const auto s = make_replay(JsonFields(spec, "source"), 0.4, kG, {});
  const auto d = s->describe();
  EXPECT_EQ(d["kind"], "replay");
  EXPECT_EQ(d["input"], "eta");
  EXPECT_EQ(d["column"], "column \"wg\"");
  EXPECT_NEAR(d["sample_step"].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(d["f_max"].get<double>(), ReplayWave::default_f_max(0.4, kG, 1 / 1.2, 25.0), 0.05);
  EXPECT_GT(d["components"].get<std::size_t>(), 10u);
  EXPECT_EQ(d["problems"]["gaps"], 0);
  EXPECT_NEAR(s->eta(0.0, 10.0), airy.eta(0.0, 10.0), 2e-4);  // 6 digits in the file

  auto message = [&](nlohmann::json change) {
    nlohmann::json bad = spec;
    bad.merge_patch(change);
    return error_of([&] { make_replay(JsonFields(bad, "source"), 0.4, kG, {}); });
  };
  EXPECT_THAT(message({{"colour", 1}}), HasSubstr("source.colour: unknown key"));
  EXPECT_THAT(message({{"x_gauge", nullptr}}), HasSubstr("source.x_gauge: missing"));
  EXPECT_THAT(message({{"f_max", 30.0}}), HasSubstr("above the Nyquist frequency 25"));
  EXPECT_THAT(message({{"f_min", 2.0}, {"f_max", 1.0}}), HasSubstr("source.f_max: must exceed"));
  EXPECT_THAT(message({{"direction", 0}}), HasSubstr("source.direction"));
  EXPECT_THAT(message({{"depth", 0.5}}), HasSubstr("source.depth"));
  EXPECT_THAT(message({{"paddle_column", 1}}), HasSubstr("not both"));
  EXPECT_THAT(message({{"column", "eta"}}), HasSubstr("source.file: " + file));
  EXPECT_THAT(message({{"file", "/nonexistent/wg.csv"}}),
              HasSubstr("source.file: \"/nonexistent/wg.csv\": cannot open for reading: no such file"));
  EXPECT_THAT(message({{"scale", 1.0}}), HasSubstr("below the bed"));  // cm read as m
  EXPECT_THAT(message({{"format", "xls"}}), HasSubstr("source.format"));
  EXPECT_THAT(message({{"dataset", "eta"}}), HasSubstr("HDF5 files only"));
  EXPECT_THAT(message({{"taper", 15.0}}), HasSubstr("source.taper"));
}

// ---------------------------------------------------------------------------------------------
// Measured data: CIEMito (DualSPHysics example 07_WavemakerFile, see ../shared/data/.../SOURCE.txt)

std::optional<fs::path> shared_data() {
  std::vector<std::string> candidates;
#ifdef WAVEBROKER_SHARED_DATA
  candidates.emplace_back(WAVEBROKER_SHARED_DATA);
#endif
  if (const char* env = std::getenv("WAVEBROKER_SHARED_DATA")) candidates.emplace_back(env);
  for (const auto& c : candidates) {
    if (fs::is_directory(fs::path(c) / "ciemito_wavemaker2d")) return fs::path(c);
  }
  return std::nullopt;
}

#define REQUIRE_CIEMITO(dir)                                                                   \
  const auto dir##_root = shared_data();                                                       \
  if (!dir##_root) {                                                                           \
    GTEST_SKIP() << "flume data not found: define WAVEBROKER_SHARED_DATA (compile definition " \
                    "or environment variable) as the path of ../shared/data";                  \
  }                                                                                            \
  const fs::path dir = *dir##_root / "ciemito_wavemaker2d"

/// How a reconstructed eta(x, t) agrees with a measured gauge record over [t0, t1].
struct Agreement {
  double rms = 0.0;          ///< [m] RMS of (measured - reconstructed)
  double H = 0.0;            ///< [m] wave height: peak-to-peak range of the measured record
  double correlation = 0.0;  ///< Pearson correlation coefficient
  std::size_t samples = 0;
};

Agreement compare(const WaveSource& source, const TimeSeries& measured, double x, double t0,
                  double t1) {
  double sum_m = 0, sum_r = 0, sum_mm = 0, sum_rr = 0, sum_mr = 0, sum_dd = 0;
  double lo = 1e9, hi = -1e9;
  Agreement out;
  for (std::size_t i = 0; i < measured.t.size(); ++i) {
    const double t = measured.t[i];
    if (t < t0 - 1e-9 || t > t1 + 1e-9) continue;
    const double m = measured.v[i], r = source.eta(x, t);
    sum_m += m, sum_r += r, sum_mm += m * m, sum_rr += r * r, sum_mr += m * r;
    sum_dd += (m - r) * (m - r);
    lo = std::min(lo, m), hi = std::max(hi, m);
    ++out.samples;
  }
  const double n = static_cast<double>(out.samples);
  out.rms = std::sqrt(sum_dd / n);
  out.H = hi - lo;
  const double cov = sum_mr / n - (sum_m / n) * (sum_r / n);
  const double var_m = sum_mm / n - (sum_m / n) * (sum_m / n);
  const double var_r = sum_rr / n - (sum_r / n) * (sum_r / n);
  out.correlation = cov / std::sqrt(var_m * var_r);
  return out;
}

TEST(ReplayCiemito, ReconstructsGauge2FromGauge1) {
  REQUIRE_CIEMITO(dir);
  const std::string file = (dir / "EXP_CaseWavemaker2D_CIEMito.txt").string();
  const double d = 0.31, x1 = 1.38, x2 = 2.83, x3 = 4.12;  // [m] SOURCE.txt
  const nlohmann::json spec = {{"kind", "replay"},
                               {"file", file},
                               {"time_column", "time_EXP"},
                               {"column", "WG1_EXP"},
                               {"x_gauge", x1}};
  const auto replay = make_replay(JsonFields(spec, "source"), d, kG, {});
  const auto gauge = [&](const char* name) {
    return read_text_series(file, cols(std::string("time_EXP"), std::string(name)));
  };
  // Gauge 2 over 4-10 s, where its record holds the steady wave train (it arrives at ~2.3 s).
  const Agreement g2 = compare(*replay, gauge("WG2_EXP"), x2, 4.0, 10.0);
  // Gauge 3 (0.12 m past the start of the structure at x = 4.0 m: reflections) over 5-10 s.
  const Agreement g3 = compare(*replay, gauge("WG3_EXP"), x3, 5.0, 10.0);
  const auto info = replay->describe();
  std::printf(
      "[ ciemito ] from gauge 1 (%zu components, %.3f-%.3f Hz, taper %.2f s):\n"
      "[ ciemito ]   gauge 2, 4-10 s: RMS %.4f m = %.3f H (H = %.4f m), correlation %.3f\n"
      "[ ciemito ]   gauge 3, 5-10 s: RMS %.4f m = %.3f H (H = %.4f m), correlation %.3f\n",
      info["components"].get<std::size_t>(), info["f_min"].get<double>(),
      info["f_max"].get<double>(), info["taper"].get<double>(), g2.rms, g2.rms / g2.H, g2.H,
      g2.correlation, g3.rms, g3.rms / g3.H, g3.H, g3.correlation);
  ::testing::Test::RecordProperty("ciemito_g2_rms_over_H", std::to_string(g2.rms / g2.H));
  ::testing::Test::RecordProperty("ciemito_g2_correlation", std::to_string(g2.correlation));
  EXPECT_EQ(g2.samples, 241u);  // 4.000, 4.025, ..., 10.000 s
  // Measured (default band f_max = 1.584 Hz, k d = pi; taper 0.5 s): RMS 0.0053 m = 0.067 H,
  // H = 0.079 m, correlation 0.981. Passing the 2nd harmonic (f_max = 2.5 Hz) makes it worse,
  // 0.089 H / 0.961: bound harmonics are carried as free waves. Bounds with a margin:
  EXPECT_LT(g2.rms / g2.H, 0.10);
  EXPECT_GT(g2.correlation, 0.96);
  // Measured 0.079 H, correlation 0.964.
  EXPECT_LT(g3.rms / g3.H, 0.12);
  EXPECT_GT(g3.correlation, 0.93);
}

TEST(ReplayCiemito, PaddleModeImposesTheDisplacementsDerivative) {
  REQUIRE_CIEMITO(dir);
  const std::string file = (dir / "CaseWavemaker2D_Piston_Movement.dat").string();
  const nlohmann::json spec = {{"kind", "replay"}, {"file", file}, {"paddle_column", 1}};
  const auto paddle = make_replay(JsonFields(spec, "source"), 0.31, kG, {});
  const auto x = read_text_series(file, cols(std::size_t{0}, std::size_t{1}));
  ASSERT_EQ(x.t.size(), 1826u);  // SOURCE.txt
  const double dt = 0.025;       // [s]
  double v_max = 0.0;
  for (std::size_t i = 1; i + 1 < x.t.size(); ++i) {
    const double v = (x.v[i + 1] - x.v[i - 1]) / (2 * dt);
    v_max = std::max(v_max, std::abs(v));
    ASSERT_NEAR(paddle->u(0.5, -0.2, x.t[i]), v, 1e-12) << "t = " << x.t[i];
  }
  EXPECT_GT(v_max, 0.1);  // piston +-0.026 m at ~1 s period: 2 pi 0.026 / 1 = 0.16 m/s
  // Between samples: linear; uniform over depth, at any x; eta = w = 0; zero outside the record.
  const double t = 5.0125;
  EXPECT_DOUBLE_EQ(paddle->u(3.0, -0.3, t), paddle->u(-1.0, 0.0, t));
  std::vector<double> z{-0.31, -0.1, 0.0, 0.05}, out(4);
  EXPECT_EQ(paddle->u_profile(1.0, z, t, out), 1u);
  for (double v : out) EXPECT_DOUBLE_EQ(v, paddle->u(1.0, 0.0, t));
  EXPECT_EQ(paddle->eta(1.0, t), 0.0);
  EXPECT_EQ(paddle->w(1.0, -0.1, t), 0.0);
  EXPECT_EQ(paddle->u(1.0, -0.1, 50.0), 0.0);
  EXPECT_EQ(paddle->describe()["input"], "paddle");
  EXPECT_EQ(paddle->describe()["samples"], 1826u);  // the resampling keeps every sample
  EXPECT_THAT(paddle->describe()["note"].get<std::string>(), HasSubstr("eta = 0"));
  nlohmann::json bad = spec;
  bad["x_gauge"] = 1.0;
  EXPECT_THAT(error_of([&] { make_replay(JsonFields(bad, "source"), 0.31, kG, {}); }),
              HasSubstr("source.x_gauge: has no meaning in paddle mode"));
}

}  // namespace
}  // namespace wavebroker::waves
