#pragma once
// Reading one measured signal s(t) (a gauge's eta, a paddle's displacement) from a data file, with
// the problems found in it, and resampling it to a uniform step.
//
// Text files: CSV (comma or semicolon), TSV or whitespace-separated columns, with or without a
// header row. The delimiter is sniffed from the first data row (';' before ',' before a tab, else
// runs of blanks); the first non-comment row is a header unless every field of it parses as a
// number. Lines starting with '#' or '%' and blank lines are skipped. With ';' as delimiter a
// decimal comma ("1,25") is accepted. A header may be split by blanks even where the data rows use
// tabs (CIEMito's files do that).
//
// HDF5 files: either a 2-D dataset [rows x columns] whose columns are chosen by 0-based index, or a
// 1-D dataset for the signal plus a 1-D dataset for time (time_dataset), which is then "column 0".
//
// What happens to imperfect data (each case reported in DataProblems, with where it is):
//   - a signal cell that is empty, "nan"/"NaN"/"inf" or missing from a short row: the row is
//     dropped, the resampling bridges it by linear interpolation;
//   - a time equal to the previous one: the later row is dropped;
//   - a gap, a time step > 1.5 x the median step: kept and bridged by linear interpolation;
// and what is refused (InputError naming the file and line, or the dataset and row):
//   - a time earlier than the previous one (order ambiguous), a missing or non-finite time,
//   - a cell that is not a number at all ("abc"), a column that does not exist,
//   - fewer than 2 usable samples.

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace wavebroker::waves {

/// A column chosen by 0-based index or by its header name.
using ColumnRef = std::variant<std::size_t, std::string>;

/// "column 3" or "column \"WG1_EXP\"".
std::string to_string(const ColumnRef& c);

/// A cell without a usable value (empty, NaN, infinite or missing from a short row).
struct MissingCell {
  std::size_t line = 0;  ///< 1-based line of a text file, or 0-based row of an HDF5 dataset
  double t = 0.0;        ///< [s] time of that row (after scale and offset)
  std::string text;      ///< what the cell held ("" when empty or missing)
};

/// A row whose time repeats the previous row's time; the row was dropped.
struct RepeatedTime {
  std::size_t line = 0;
  double t = 0.0;  ///< [s]
};

/// A time step longer than 1.5 x the median step (linearly bridged by the resampling).
struct Gap {
  std::size_t line = 0;   ///< line (row) of the sample after the gap
  double t_before = 0.0;  ///< [s] last time before the gap
  double t_after = 0.0;   ///< [s] first time after it
};

struct DataProblems {
  std::vector<MissingCell> missing_cells;
  std::vector<RepeatedTime> repeated_times;
  std::vector<Gap> gaps;

  bool empty() const { return missing_cells.empty() && repeated_times.empty() && gaps.empty(); }
  /// One line per kind of problem, listing the first `max_listed` of each with line and time, e.g.
  /// "2 missing/NaN cells (line 12 t=0.275 s "nan"; line 30 t=0.725 s "")".
  /// `where` names the position ("line" for text, "row" for HDF5).
  std::string summary(std::size_t max_listed = 5, const std::string& where = "line") const;
};

/// The samples kept from a file: times strictly increasing.
struct TimeSeries {
  std::vector<double> t;               ///< [s] after time_scale and time_offset
  std::vector<double> v;               ///< signal, after scale (e.g. [m])
  std::string origin;                  ///< "file.csv, column \"WG1\"" (for messages and describe())
  std::string location_word = "line";  ///< "line" (text) or "row" (HDF5), used in messages
  DataProblems problems;

  double duration() const { return t.empty() ? 0.0 : t.back() - t.front(); }
  /// Median of the time steps [s] (robust against a few gaps).
  double median_step() const;
};

struct SeriesColumns {
  ColumnRef time = std::size_t{0};
  ColumnRef value = std::size_t{1};
  double scale = 1.0;        ///< signal unit factor, e.g. 0.01 for cm -> m
  double time_scale = 1.0;   ///< time unit factor, e.g. 1e-3 for ms -> s
  double time_offset = 0.0;  ///< [s] added to the (scaled) time
};

/// What the text sniffer decided (exposed for tests and messages).
struct TextLayout {
  enum class Delimiter { comma, semicolon, tab, whitespace } delimiter = Delimiter::whitespace;
  bool header = false;
  bool decimal_comma = false;
  std::vector<std::string> names;  ///< header names (empty without a header)
};

/// Limits on what a replay reads (user input: a record may come from any client's hello).
inline constexpr std::size_t kMaxResampled = std::size_t{1} << 22;  ///< samples after resampling
inline constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{256} << 20;  ///< 256 MiB

/// Throws InputError unless `path` is a regular file of at most kMaxFileBytes (no devices,
/// pipes or directories).
void require_regular_file(const std::string& path);

/// Reads one signal from a text file. Throws InputError "<file>:<line>: ..." for bad input.
/// `name`: what messages call the file (default: `path`), e.g. the user's name for a file opened
/// as /proc/self/fd/N. Messages never quote the file's contents.
TimeSeries read_text_series(const std::string& path, const SeriesColumns& columns,
                            TextLayout* layout = nullptr, const std::string& name = {});

struct Hdf5Datasets {
  std::string dataset;       ///< 2-D table [rows x columns], or 1-D signal
  std::string time_dataset;  ///< 1-D time; required with a 1-D dataset, optional with a table
};

/// Reads one signal from an HDF5 file. Column references must be indices (an HDF5 table has no
/// header); with a 1-D dataset the signal is index 0. Throws InputError naming the file and the
/// dataset ("<file>: dataset \"<name>\", row <r>: ...").
TimeSeries read_hdf5_series(const std::string& path, const Hdf5Datasets& datasets,
                            const SeriesColumns& columns, const std::string& name = {});

/// Whether the file starts with the HDF5 signature "\x89HDF\r\n\x1a\n" (false if unreadable).
bool looks_like_hdf5(const std::string& path);

/// A signal on a uniform time grid t_i = t0 + i dt, i = 0 .. size-1.
struct UniformSeries {
  double t0 = 0.0;  ///< [s]
  double dt = 0.0;  ///< [s]
  std::vector<double> v;

  double t_end() const { return v.empty() ? t0 : t0 + dt * static_cast<double>(v.size() - 1); }
};

/// Linear interpolation of `s` onto t_i = t.front() + i dt for every t_i <= t.back() (+1e-6 dt).
/// `dt` <= 0 means the median step. Exact for data that is linear in t.
UniformSeries resample_uniform(const TimeSeries& s, double dt = 0.0);

}  // namespace wavebroker::waves
