#include "sph_client/case/table_output.hpp"

#include <H5Cpp.h>

#include <cmath>
#include <stdexcept>

namespace wavebroker::sph {

TableOutput::TableOutput(std::string csv_path, std::vector<Column> columns)
    : path_(std::move(csv_path)), columns_(std::move(columns)), csv_(path_) {
  if (!csv_) throw std::runtime_error(path_ + ": cannot create the file");
  if (columns_.empty()) throw std::logic_error("TableOutput: no columns");
  csv_.precision(10);
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    csv_ << (k ? "," : "") << columns_[k].name << " [" << columns_[k].unit << "]";
  }
  csv_ << '\n' << std::flush;
}

void TableOutput::append(const std::vector<double>& values) {
  if (values.size() != columns_.size()) throw std::logic_error("TableOutput: row width");
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) csv_ << ',';
    if (std::isnan(values[k])) {
      csv_ << "nan";
    } else {
      csv_ << values[k];
    }
  }
  csv_ << '\n' << std::flush;
  if (!csv_) throw std::runtime_error(path_ + ": write failed");
  data_.insert(data_.end(), values.begin(), values.end());
}

void TableOutput::write_hdf5(const std::string& h5_path, const std::string& name, bool create) const {
  try {
    H5::H5File file(h5_path, create ? H5F_ACC_TRUNC : H5F_ACC_RDWR);
    const hsize_t dims[2] = {rows(), columns_.size()};
    H5::DataSet ds = file.createDataSet(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(2, dims));
    if (!data_.empty()) ds.write(data_.data(), H5::PredType::NATIVE_DOUBLE);
    std::string names, units;
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      names += (k ? "," : "") + columns_[k].name;
      units += (k ? "," : "") + columns_[k].unit;
    }
    H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
    ds.createAttribute("columns", type, H5::DataSpace(H5S_SCALAR)).write(type, names);
    ds.createAttribute("units", type, H5::DataSpace(H5S_SCALAR)).write(type, units);
  } catch (const H5::Exception& e) {
    throw std::runtime_error(h5_path + ": HDF5 error writing " + name + ": " + e.getDetailMsg());
  }
}

}  // namespace wavebroker::sph
