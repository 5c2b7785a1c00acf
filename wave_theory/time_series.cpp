#include "wave_theory/time_series.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>

#include <H5Cpp.h>

#include "common/format.hpp"
#include "common/input_error.hpp"

namespace wavebroker::waves {
namespace {

constexpr double kGapFactor = 1.5;  ///< a step > 1.5 x the median step is a gap

std::string format_number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

/// What a cell holds: a finite number, a missing value (empty / NaN / inf), or text.
struct Cell {
  enum class Kind { number, missing, text } kind = Kind::missing;
  double value = 0.0;
};

Cell parse_cell(std::string_view raw, bool decimal_comma) {
  std::string s(trim(raw));
  if (s.empty()) return {Cell::Kind::missing, 0.0};
  if (decimal_comma) std::replace(s.begin(), s.end(), ',', '.');
  const char* begin = s.data();
  const char* end = s.data() + s.size();
  if (*begin == '+') ++begin;  // from_chars does not take a leading '+'
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(begin, end, x);
  if (ec == std::errc::result_out_of_range) return {Cell::Kind::missing, 0.0};
  if (ec != std::errc() || ptr != end) return {Cell::Kind::text, 0.0};
  if (!std::isfinite(x)) return {Cell::Kind::missing, 0.0};  // "nan", "inf"
  return {Cell::Kind::number, x};
}

using Delimiter = TextLayout::Delimiter;

Delimiter sniff_delimiter(std::string_view line) {
  if (line.find(';') != std::string_view::npos) return Delimiter::semicolon;
  if (line.find(',') != std::string_view::npos) return Delimiter::comma;
  if (line.find('\t') != std::string_view::npos) return Delimiter::tab;
  return Delimiter::whitespace;
}

std::vector<std::string_view> split(std::string_view line, Delimiter d) {
  std::vector<std::string_view> out;
  if (d == Delimiter::whitespace) {
    std::size_t i = 0;
    while (true) {
      i = line.find_first_not_of(" \t\r", i);
      if (i == std::string_view::npos) break;
      const std::size_t j = std::min(line.find_first_of(" \t\r", i), line.size());
      out.push_back(line.substr(i, j - i));
      i = j;
    }
    return out;
  }
  const char c = d == Delimiter::comma ? ',' : d == Delimiter::semicolon ? ';' : '\t';
  std::size_t i = 0;
  while (true) {
    const std::size_t j = line.find(c, i);
    out.push_back(trim(line.substr(i, j == std::string_view::npos ? line.npos : j - i)));
    if (j == std::string_view::npos) break;
    i = j + 1;
  }
  return out;
}

bool all_numeric(const std::vector<std::string_view>& fields, bool decimal_comma) {
  return std::none_of(fields.begin(), fields.end(), [&](std::string_view f) {
    return parse_cell(f, decimal_comma).kind == Cell::Kind::text;
  });
}

/// Collects rows into a TimeSeries, applying the policy of the header comment. `where(line)` gives
/// the message prefix ("data.csv:12" or "data.h5: dataset /table, row 11").
class SeriesBuilder {
 public:
  SeriesBuilder(const SeriesColumns& c, std::function<std::string(std::size_t)> where)
      : c_(c), where_(std::move(where)) {}

  void add(std::size_t line, Cell time, Cell value, std::string_view value_text) {
    if (time.kind != Cell::Kind::number) {
      throw InputError(where_(line) + ": the time cell (" + to_string(c_.time) + ") is " +
                       (time.kind == Cell::Kind::text ? "not a number" : "empty or not finite") +
                       "; every row needs a time");
    }
    if (value.kind == Cell::Kind::text) {
      throw InputError(where_(line) + ": " + to_string(c_.value) + " holds " +
                       excerpt(value_text) + ", which is not a number");
    }
    const double t = time.value * c_.time_scale + c_.time_offset;
    if (have_time_ && t < last_t_) {
      throw InputError(where_(line) + ": time " + format_number(t) + " s is earlier than the " +
                       format_number(last_t_) + " s before it (" + where_(last_line_) +
                       "); times must increase");
    }
    if (have_time_ && t == last_t_) {
      out_.problems.repeated_times.push_back({line, t});
      return;
    }
    times_.push_back(t);
    lines_.push_back(line);
    have_time_ = true;
    last_t_ = t;
    last_line_ = line;
    if (value.kind == Cell::Kind::missing) {
      out_.problems.missing_cells.push_back({line, t, std::string(trim(value_text))});
      return;
    }
    out_.t.push_back(t);
    out_.v.push_back(value.value * c_.scale);
  }

  TimeSeries finish(std::string origin, std::string location_word, const std::string& file) {
    out_.origin = std::move(origin);
    out_.location_word = std::move(location_word);
    if (out_.t.size() < 2) {
      throw InputError(file + ": " + out_.origin + " has " + std::to_string(out_.t.size()) +
                       " usable sample(s); at least 2 are needed");
    }
    // Gaps are judged on the time stamps of every row (a NaN value is a missing cell, not a gap).
    std::vector<double> steps;
    for (std::size_t i = 1; i < times_.size(); ++i) steps.push_back(times_[i] - times_[i - 1]);
    const double median = median_of(steps);
    for (std::size_t i = 1; i < times_.size(); ++i) {
      if (times_[i] - times_[i - 1] > kGapFactor * median) {
        out_.problems.gaps.push_back({lines_[i], times_[i - 1], times_[i]});
      }
    }
    return std::move(out_);
  }

  static double median_of(std::vector<double> x) {
    if (x.empty()) return 0.0;
    const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
    std::nth_element(x.begin(), mid, x.end());
    return *mid;
  }

 private:
  SeriesColumns c_;
  std::function<std::string(std::size_t)> where_;
  TimeSeries out_;
  std::vector<double> times_;       // every accepted row's time (also rows with a missing value)
  std::vector<std::size_t> lines_;  // their lines
  bool have_time_ = false;
  double last_t_ = 0.0;
  std::size_t last_line_ = 0;
};

std::size_t resolve_column(const ColumnRef& c, const TextLayout& layout, std::size_t n_columns,
                           const std::string& where, const char* role) {
  std::size_t index = 0;
  if (const auto* name = std::get_if<std::string>(&c)) {
    if (!layout.header) {
      throw InputError(where + ": the file has no header row, so the " + std::string(role) +
                       " column must be a 0-based index, not " + excerpt(*name));
    }
    const auto it = std::find(layout.names.begin(), layout.names.end(), *name);
    if (it == layout.names.end()) {
      // The header's names are the file's contents: never quoted (the file may not be the user's).
      throw InputError(where + ": no " + std::string(role) + " column named " + excerpt(*name) +
                       " among the header's " + std::to_string(layout.names.size()) +
                       " names (matched exactly; `head -1` the file to see them)");
    }
    index = static_cast<std::size_t>(it - layout.names.begin());
  } else {
    index = std::get<std::size_t>(c);
  }
  if (index >= n_columns) {
    throw InputError(where + ": " + std::string(role) + " column " + std::to_string(index) +
                     " does not exist; the data rows have " + std::to_string(n_columns) +
                     " columns (0-based indices 0.." + std::to_string(n_columns - 1) + ")");
  }
  return index;
}

}  // namespace

std::string to_string(const ColumnRef& c) {
  if (const auto* name = std::get_if<std::string>(&c)) return "column " + excerpt(*name);
  return "column " + std::to_string(std::get<std::size_t>(c));
}

std::string DataProblems::summary(std::size_t max_listed, const std::string& where) const {
  std::ostringstream s;
  auto list = [&](const auto& items, const char* what, auto&& one) {
    if (items.empty()) return;
    if (s.tellp() > 0) s << "\n";
    s << items.size() << " " << what << " (";
    for (std::size_t i = 0; i < items.size() && i < max_listed; ++i) {
      s << (i ? "; " : "") << one(items[i]);
    }
    if (items.size() > max_listed) s << "; ...";
    s << ")";
  };
  list(missing_cells, "missing/NaN cells, rows dropped", [&](const MissingCell& m) {
    return where + " " + std::to_string(m.line) + " t=" + format_number(m.t) + " s";
  });
  list(repeated_times, "repeated times, later rows dropped", [&](const RepeatedTime& r) {
    return where + " " + std::to_string(r.line) + " t=" + format_number(r.t) + " s";
  });
  list(gaps, "gaps (step > 1.5 x median), bridged linearly", [&](const Gap& g) {
    return where + " " + std::to_string(g.line) + " " + format_number(g.t_before) + "-" +
           format_number(g.t_after) + " s";
  });
  return s.str();
}

double TimeSeries::median_step() const {
  std::vector<double> steps;
  for (std::size_t i = 1; i < t.size(); ++i) steps.push_back(t[i] - t[i - 1]);
  return SeriesBuilder::median_of(std::move(steps));
}

void require_regular_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw InputError(path + ": cannot open the file for reading (it does not exist)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(path + ": not a regular file (data files must be ordinary files)");
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxFileBytes) {
    throw InputError(path + ": larger than the " + std::to_string(kMaxFileBytes >> 20) +
                     " MiB accepted for a measured record");
  }
}

TimeSeries read_text_series(const std::string& open_path, const SeriesColumns& columns,
                            TextLayout* layout_out, const std::string& name) {
  const std::string& path = name.empty() ? open_path : name;  // what messages call it
  require_regular_file(open_path);
  std::ifstream in(open_path);
  if (!in) throw InputError(path + ": cannot open the file for reading");
  auto where = [&path](std::size_t line) { return path + ":" + std::to_string(line); };

  // The content lines (not blank, not comments), with their 1-based line numbers.
  std::vector<std::pair<std::size_t, std::string>> rows;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#' || content.front() == '%') continue;
    rows.emplace_back(number, line);
  }
  if (rows.empty()) throw InputError(path + ": the file holds no data rows");

  // Sniff: header or not, then the delimiter of the first data row.
  TextLayout layout;
  const Delimiter first = sniff_delimiter(rows[0].second);
  layout.header = !all_numeric(split(rows[0].second, first), first == Delimiter::semicolon);
  const std::size_t first_data = layout.header ? 1 : 0;
  if (first_data >= rows.size()) {
    throw InputError(where(rows[0].first) + ": a header but no data rows");
  }
  const std::string& sample = rows[first_data].second;
  layout.delimiter = sniff_delimiter(sample);
  const auto sample_fields = split(sample, layout.delimiter);
  if (layout.delimiter == Delimiter::semicolon) {
    layout.decimal_comma = std::any_of(sample_fields.begin(), sample_fields.end(),
                                       [](std::string_view f) { return f.find(',') != f.npos; });
  }
  const std::size_t n_columns = sample_fields.size();
  if (layout.header) {
    // A header may be blank-separated where the data rows use tabs: take the split that matches.
    auto names = split(rows[0].second, layout.delimiter);
    if (names.size() != n_columns) names = split(rows[0].second, Delimiter::whitespace);
    if (names.size() != n_columns) {
      throw InputError(where(rows[0].first) + ": the header has " +
                       std::to_string(split(rows[0].second, layout.delimiter).size()) +
                       " names but the first data row (line " +
                       std::to_string(rows[first_data].first) + ") has " +
                       std::to_string(n_columns) + " columns");
    }
    for (auto n : names) layout.names.emplace_back(n);
  }
  const std::string first_where = where(rows[first_data].first);
  const std::size_t time_index =
      resolve_column(columns.time, layout, n_columns, first_where, "time");
  const std::size_t value_index =
      resolve_column(columns.value, layout, n_columns, first_where, "signal");

  if (time_index == value_index) {
    throw InputError(first_where + ": the signal column is the time column (" +
                     std::to_string(time_index) + ")");
  }
  SeriesBuilder builder(columns, where);
  for (std::size_t r = first_data; r < rows.size(); ++r) {
    const auto fields = split(rows[r].second, layout.delimiter);
    const std::string_view time_text = time_index < fields.size() ? fields[time_index] : "";
    const std::string_view value_text = value_index < fields.size() ? fields[value_index] : "";
    builder.add(rows[r].first, parse_cell(time_text, layout.decimal_comma),
                parse_cell(value_text, layout.decimal_comma), value_text);
  }
  if (layout_out != nullptr) *layout_out = layout;
  return builder.finish(path + ", " + to_string(columns.value), "line", path);
}

namespace {

struct Hdf5Array {
  std::vector<double> data;
  hsize_t rows = 0, columns = 1;
};

Hdf5Array read_dataset(H5::H5File& file, const std::string& path, const std::string& name) {
  const std::string where = path + ": dataset \"" + name + "\"";
  H5::DataSet ds;
  try {
    ds = file.openDataSet(name);
  } catch (const H5::Exception&) {
    throw InputError(where + " does not exist (or is not a dataset)");
  }
  try {
    const H5T_class_t type = ds.getTypeClass();
    if (type != H5T_FLOAT && type != H5T_INTEGER) {
      throw InputError(where + ": holds non-numeric data; expected floats or integers");
    }
    const H5::DataSpace space = ds.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank != 1 && rank != 2) {
      throw InputError(where + ": has rank " + std::to_string(rank) +
                       "; expected 1 (a series) or 2 (rows x columns)");
    }
    hsize_t dims[2] = {0, 1};
    space.getSimpleExtentDims(dims);
    Hdf5Array a;
    a.rows = dims[0];
    a.columns = rank == 2 ? dims[1] : 1;
    if (a.columns == 0 || a.rows > kMaxResampled || a.columns > 64 ||
        a.rows * a.columns > 64 * kMaxResampled) {
      throw InputError(where + ": " + std::to_string(a.rows) + " x " + std::to_string(a.columns) +
                       " values; at most " + std::to_string(kMaxResampled) +
                       " rows of at most 64 columns are read");
    }
    a.data.resize(static_cast<std::size_t>(a.rows * a.columns));
    if (!a.data.empty()) ds.read(a.data.data(), H5::PredType::NATIVE_DOUBLE);
    return a;
  } catch (const H5::Exception& e) {
    throw InputError(where + ": cannot be read (" + e.getDetailMsg() + ")");
  }
}

std::size_t column_index(const ColumnRef& c, hsize_t n_columns, const std::string& where,
                         const char* role) {
  const auto* index = std::get_if<std::size_t>(&c);
  if (index == nullptr) {
    throw InputError(where + ": an HDF5 table has no header; choose the " + std::string(role) +
                     " column by 0-based index, not " + to_string(c));
  }
  if (*index >= n_columns) {
    throw InputError(where + ": " + std::string(role) + " column " + std::to_string(*index) +
                     " does not exist; the dataset has " + std::to_string(n_columns) +
                     " column(s)");
  }
  return *index;
}

Cell number_cell(double x) {
  return std::isfinite(x) ? Cell{Cell::Kind::number, x} : Cell{Cell::Kind::missing, 0.0};
}

}  // namespace

TimeSeries read_hdf5_series(const std::string& open_path, const Hdf5Datasets& names,
                            const SeriesColumns& columns, const std::string& name) {
  const std::string& path = name.empty() ? open_path : name;  // what messages call it
  H5::Exception::dontPrint();
  require_regular_file(open_path);
  std::optional<H5::H5File> file;
  try {
    file.emplace(open_path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw InputError(path + ": cannot open as an HDF5 file (" + e.getDetailMsg() + ")");
  }
  if (names.dataset.empty()) throw InputError(path + ": no dataset named for the signal");
  const Hdf5Array table = read_dataset(*file, path, names.dataset);
  const std::string where_table = path + ": dataset \"" + names.dataset + "\"";
  const std::size_t value_col = column_index(columns.value, table.columns, where_table, "signal");

  Hdf5Array time;
  std::size_t time_col = 0;
  const std::string& time_name = names.time_dataset;
  if (!time_name.empty()) {
    time = read_dataset(*file, path, time_name);
    if (time.columns != 1) {
      throw InputError(path + ": dataset \"" + time_name + "\": time must be a 1-D dataset");
    }
    if (time.rows != table.rows) {
      throw InputError(path + ": dataset \"" + time_name + "\" has " + std::to_string(time.rows) +
                       " times but \"" + names.dataset + "\" has " + std::to_string(table.rows) +
                       " rows");
    }
  } else {
    if (table.columns == 1) {
      throw InputError(where_table + ": is 1-D, so time_dataset must name the 1-D time dataset");
    }
    time_col = column_index(columns.time, table.columns, where_table, "time");
    if (time_col == value_col) {
      throw InputError(where_table + ": the signal column is the time column (" +
                       std::to_string(time_col) + ")");
    }
  }
  auto where = [&](std::size_t row) {
    return path + ": dataset \"" + names.dataset + "\", row " + std::to_string(row);
  };
  SeriesBuilder builder(columns, where);
  for (std::size_t r = 0; r < table.rows; ++r) {
    const double t = time.data.empty() ? table.data[r * table.columns + time_col] : time.data[r];
    const double v = table.data[r * table.columns + value_col];
    builder.add(r, number_cell(t), number_cell(v), std::isfinite(v) ? "" : format_number(v));
  }
  return builder.finish(path + ", dataset \"" + names.dataset + "\" " + to_string(columns.value),
                        "row", path);
}

bool looks_like_hdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  if (!in.read(head, 8)) return false;
  return std::string_view(head, 8) == std::string_view("\x89HDF\r\n\x1a\n", 8);
}

UniformSeries resample_uniform(const TimeSeries& s, double dt) {
  UniformSeries out;
  if (s.t.size() < 2) return out;
  out.dt = dt > 0.0 ? dt : s.median_step();
  out.t0 = s.t.front();
  // 1e-6 allows for round-off in a median step read from decimal text.
  const double samples = std::floor(s.duration() / out.dt + 1e-6) + 1.0;
  if (!(samples >= 4.0) || !(samples <= static_cast<double>(kMaxResampled))) {
    throw InputError(s.origin + ": resampling " + number_text(s.duration()) + " s at " +
                     number_text(out.dt) + " s gives " + number_text(samples) +
                     " samples; between 4 and " + std::to_string(kMaxResampled) +
                     " are supported (a stray time value, or a record too long?)");
  }
  const auto n = static_cast<std::size_t>(samples);
  out.v.resize(n);
  std::size_t j = 0;  // s.t[j] <= t_i < s.t[j + 1]
  for (std::size_t i = 0; i < n; ++i) {
    const double t = out.t0 + out.dt * static_cast<double>(i);
    while (j + 2 < s.t.size() && s.t[j + 1] <= t) ++j;
    // eta(t) = eta_j + (eta_{j+1} - eta_j) (t - t_j) / (t_{j+1} - t_j), clamped to the last sample.
    const double w = std::clamp((t - s.t[j]) / (s.t[j + 1] - s.t[j]), 0.0, 1.0);
    out.v[i] = s.v[j] + w * (s.v[j + 1] - s.v[j]);
  }
  return out;
}

}  // namespace wavebroker::waves
