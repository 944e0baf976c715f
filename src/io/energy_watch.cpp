#include "io/energy_watch.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace mixsph {

EnergyWatch::EnergyWatch(double initialTotal, double floor)
    : initial_(initialTotal), floor_(floor), reference_(std::max({initialTotal, floor, 0.0})), last_(initialTotal) {}

void EnergyWatch::save(ByteWriter& out) const {
  for (double v : {initial_, floor_, reference_, last_, largest_}) out.put(v);
  out.put<std::uint8_t>(warned_);
}

EnergyWatch EnergyWatch::load(ByteReader& in) {
  const double initial = in.get<double>(), floor = in.get<double>();
  EnergyWatch w(initial, floor);
  w.reference_ = in.get<double>();
  w.last_ = in.get<double>();
  w.largest_ = in.get<double>();
  w.warned_ = in.get<std::uint8_t>() != 0;
  return w;
}

double EnergyWatch::growth(double total) const {
  const double gain = total - initial_;
  if (reference_ > 0) return gain / reference_;
  return gain > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

std::optional<std::string> EnergyWatch::observe(std::uint64_t frame, double time, double total) {
  last_ = total;
  const double g = growth(total);
  largest_ = std::max(largest_, g);
  if (warned_ || !(g > kTolerance)) return std::nullopt;
  warned_ = true;
  char of[96] = "";  // what the percentage is of, where that is not E(0)
  if (reference_ > initial_) std::snprintf(of, sizeof of, " of M |g| h = %.4g J (E(0) is smaller)", floor_);
  char line[320];
  if (reference_ > 0)
    std::snprintf(line, sizeof line,
                  "total energy (kinetic + potential) grew by %.3g %%%s at frame %llu (t = %.6g s): %.6g J, "
                  "from %.6g J at the start; with no inflow or moving walls it can only fall (time step too long? "
                  "see kinetic_energy, potential_energy in stats.csv)",
                  100 * g, of, static_cast<unsigned long long>(frame), time, total, initial_);
  else
    std::snprintf(line, sizeof line,
                  "total energy (kinetic + potential) grew from 0 J to %.6g J at frame %llu (t = %.6g s), without "
                  "gravity or initial motion to convert (see kinetic_energy in stats.csv)",
                  total, static_cast<unsigned long long>(frame), time);
  return std::string(line);
}

}  // namespace mixsph
