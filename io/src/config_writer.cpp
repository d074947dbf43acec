#include "loadcomp/io/config_writer.hpp"

#include <fstream>
#include <stdexcept>
#include <string_view>

#include "loadcomp/io/csv.hpp"

namespace loadcomp::io {

namespace {

std::string exact(double x) {
  char buffer[kMaxNumberChars];
  return std::string(buffer, format_exact(x, buffer));
}

/// Each line of text as a YAML comment at this indentation.
std::string commented(std::string_view text, std::string_view indent) {
  std::string out;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    out.append(indent).append("# ").append(text.substr(0, end)).append("\n");
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return out;
}

}  // namespace

std::string format_load_section(const LoadSection& section) {
  const load::InertialParameters& L = section.load;
  std::string y = commented(section.comment, "");
  y += "load:\n";
  y += "  mass: " + exact(L.mass()) + "  # kg\n";
  const Eigen::Vector3d c = L.com();
  y += "  com: [" + exact(c(0)) + ", " + exact(c(1)) + ", " + exact(c(2)) + "]  # m, sensor frame\n";
  const Eigen::Matrix3d I = L.inertia_com();
  y += "  inertia_com: {xx: " + exact(I(0, 0)) + ", xy: " + exact(I(0, 1)) + ", xz: " +
       exact(I(0, 2)) + ", yy: " + exact(I(1, 1)) + ", yz: " + exact(I(1, 2)) +
       ", zz: " + exact(I(2, 2)) + "}  # kg m^2\n";
  y += commented(section.uncertainty_comment, "  ");
  y += "  uncertainty:\n    relative: " + exact(section.uncertainty_relative) +
       "\n    absolute: [";
  for (int j = 0; j < 10; ++j)
    y += std::string(j > 0 ? ", " : "") + exact(section.uncertainty_absolute(j));
  y += "]\n";
  return y;
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace loadcomp::io
