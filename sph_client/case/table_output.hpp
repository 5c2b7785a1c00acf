#pragma once
// A time-series table written two ways: a CSV file that gets one flushed line per row (so a run
// that is killed keeps every row written so far), and the same rows as a 2-D HDF5 dataset
// (rows x columns, float64, a "columns" attribute with the comma-separated names), written by
// write_hdf5 at the end of a run or when it stops on an error.

#include <fstream>
#include <string>
#include <vector>

namespace wavebroker::sph {

class TableOutput {
 public:
  /// Creates (truncates) csv_path and writes the header line. Throws std::runtime_error naming
  /// the file when it cannot be opened.
  TableOutput(std::string csv_path, std::vector<std::string> columns);

  /// Appends one row (values.size() must equal the column count; NaN is written as "nan").
  void append(const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return data_.size() / columns_.size(); }

  /// Writes the rows as dataset `name` into the HDF5 file at h5_path (created when `create`,
  /// else opened read-write). Throws std::runtime_error naming the file on failure.
  void write_hdf5(const std::string& h5_path, const std::string& name, bool create) const;

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<double> data_;  // row-major
  std::ofstream csv_;
};

}  // namespace wavebroker::sph
