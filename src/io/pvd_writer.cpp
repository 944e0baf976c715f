#include "io/pvd_writer.hpp"

#include <charconv>

#include "io/atomic_file.hpp"
#include "io/vtu_writer.hpp"

namespace mixsph {

namespace {

// Shortest text that reads back as the same double: ParaView matches frames by time.
std::string exactNumber(double v) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

}  // namespace

PvdWriter::PvdWriter(std::string path) : path_(std::move(path)) {
  writeFileAtomically(path_, encode(entries_));
}

PvdWriter::PvdWriter(std::string path, std::vector<Entry> entries)
    : path_(std::move(path)), entries_(std::move(entries)) {
  writeFileAtomically(path_, encode(entries_));
}

void PvdWriter::add(double time, const std::string& file) {
  entries_.push_back({time, file});
  writeFileAtomically(path_, encode(entries_));
}

std::string PvdWriter::encode(const std::vector<Entry>& entries) {
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const Entry& e : entries)
    out += "    <DataSet timestep=\"" + exactNumber(e.time) + "\" group=\"\" part=\"0\" file=\"" + escapeXml(e.file) +
           "\"/>\n";
  out += "  </Collection>\n</VTKFile>\n";
  return out;
}

}  // namespace mixsph
