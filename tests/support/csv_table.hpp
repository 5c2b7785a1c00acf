#pragma once
// The tables sph_client writes (gauges.csv, diagnostics.csv, body.csv), read back for tests: a
// header of "name [unit]" cells, then rows of numbers ("nan" allowed).

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace wavebroker::testing_support {

struct CsvTable {
  std::vector<std::string> names, units;
  std::vector<std::vector<double>> rows;

  /// Index of the column `name`; throws when there is none.
  std::size_t index(const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == name) return k;
    }
    throw std::out_of_range("no column " + name);
  }
  const std::string& unit(const std::string& name) const { return units[index(name)]; }
  std::vector<double> col(const std::string& name) const {
    const std::size_t k = index(name);
    std::vector<double> out;
    for (const auto& r : rows) out.push_back(r[k]);
    return out;
  }
};

inline CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  CsvTable t;
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) {
    const auto open = cell.rfind(" [");
    const bool has_unit = open != std::string::npos && cell.back() == ']';
    t.names.push_back(has_unit ? cell.substr(0, open) : cell);
    t.units.push_back(has_unit ? cell.substr(open + 2, cell.size() - open - 3) : "");
  }
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> r;
    for (std::string cell; std::getline(ls, cell, ',');) r.push_back(std::stod(cell));
    if (r.size() == t.names.size()) t.rows.push_back(r);
  }
  return t;
}

}  // namespace wavebroker::testing_support
