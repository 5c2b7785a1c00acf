#pragma once
// A time-series table written two ways: a CSV file that gets one flushed line per row (so a run
// that is killed keeps every row written so far), its header "name [unit],...", and the same rows
// as a 2-D HDF5 dataset (rows x columns, float64, attributes "columns" and "units" with the
// comma-separated names and units), written by write_hdf5 at the end of a run or when it stops on
// an error. Units are SI ("-" for counts and ratios).

#include <fstream>
#include <string>
#include <vector>

namespace wavebroker::sph {

struct Column {
  std::string name;
  std::string unit;  ///< SI, e.g. "m", "m/s", "J/m"; "-" for counts and ratios
};

class TableOutput {
 public:
  /// Creates (truncates) csv_path and writes the header line. Throws std::runtime_error naming
  /// the file when it cannot be opened.
  TableOutput(std::string csv_path, std::vector<Column> columns);

  /// Appends one row (values.size() must equal the column count; NaN is written as "nan").
  void append(const std::vector<double>& values);

  const std::vector<Column>& columns() const { return columns_; }
  std::size_t rows() const { return data_.size() / columns_.size(); }

  /// Writes the rows as dataset `name` into the HDF5 file at h5_path (created when `create`,
  /// else opened read-write). Throws std::runtime_error naming the file on failure.
  void write_hdf5(const std::string& h5_path, const std::string& name, bool create) const;

 private:
  std::string path_;
  std::vector<Column> columns_;
  std::vector<double> data_;  // row-major
  std::ofstream csv_;
};

}  // namespace wavebroker::sph
