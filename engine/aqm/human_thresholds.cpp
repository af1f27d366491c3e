#include "engine/aqm/human_thresholds.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "engine/util/error.hpp"

namespace wt {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::vector<HumanThreshold> read_human_thresholds(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line)) throw Error(path + ": empty file");
  const std::vector<std::string> header = split(line);
  auto column = [&](const char* name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw Error(path + ":1: no column '" + name + "'");
  };
  const std::size_t c_dataset = column("dataset"), c_lum = column("luminance"),
                    c_freq = column("s_frequency"), c_sigma = column("ge_sigma"),
                    c_temp = column("t_frequency"), c_sens = column("sensitivity");
  std::vector<HumanThreshold> rows;
  for (int number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    auto number_at = [&](std::size_t c, const char* name) {
      try {
        if (c >= cells.size()) throw std::invalid_argument("missing");
        std::size_t used = 0;
        const double v = std::stod(cells[c], &used);
        if (used != cells[c].size() || !std::isfinite(v))
          throw std::invalid_argument("bad");
        return v;
      } catch (const std::logic_error&) {
        throw Error(path + ":" + std::to_string(number) + ": column '" + name +
                    "' is not a finite number");
      }
    };
    HumanThreshold r;
    r.dataset = c_dataset < cells.size() ? cells[c_dataset] : "";
    r.luminance = number_at(c_lum, "luminance");
    r.frequency_cpd = number_at(c_freq, "s_frequency");
    r.sigma_deg = number_at(c_sigma, "ge_sigma");
    r.temporal_hz = number_at(c_temp, "t_frequency");
    r.sensitivity = number_at(c_sens, "sensitivity");
    if (r.frequency_cpd <= 0 || r.sensitivity <= 0)
      throw Error(path + ":" + std::to_string(number) +
                  ": frequency and sensitivity must be > 0");
    rows.push_back(r);
  }
  return rows;
}

}  // namespace wt
