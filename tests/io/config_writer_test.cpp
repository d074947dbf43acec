// io::format_load_section: the text parse_config reads back to the same load and uncertainty,
// with the comments where they belong.

#include "loadcomp/io/config_writer.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include "loadcomp/io/config.hpp"
#include "support/temp_path.hpp"

namespace loadcomp::io {
namespace {

LoadSection tilted_cylinder() {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, -2.0, 0.5).normalized())
                                .toRotationMatrix();
  LoadSection s;
  s.load = load::InertialParameters::from_com_inertia(
      2.3, Eigen::Vector3d(0.012, -0.03, 0.045),
      R * load::InertialParameters::solid_cylinder_inertia(2.3, 0.05, 0.12) * R.transpose());
  s.uncertainty_relative = 0.015;
  for (int j = 0; j < 10; ++j) s.uncertainty_absolute(j) = (j + 1) * 1.0 / 3.0e4;
  return s;
}

TEST(FormatLoadSection, ParsesBackToTheSameLoadAndUncertainty) {
  const LoadSection s = tilted_cylinder();
  const Config config = parse_config(format_load_section(s), "section");
  const load::InertialParameters& parsed = config.contact.compensation.load;
  EXPECT_EQ(parsed.mass(), s.load.mass());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(parsed.com()(i), s.load.com()(i), 1e-16) << i;
  const Vector10d& phi = s.load.vector();
  for (int j = 0; j < 10; ++j)
    EXPECT_NEAR(parsed.vector()(j), phi(j), 1e-15 * std::max(std::abs(phi(j)), 1e-3)) << j;
  EXPECT_EQ(config.contact.threshold.load_relative, s.uncertainty_relative);
  for (int j = 0; j < 10; ++j)
    EXPECT_EQ(config.contact.threshold.load_absolute(j), s.uncertainty_absolute(j)) << j;
  // Only the load section: everything else keeps its default.
  EXPECT_EQ(config.rate, Config{}.rate);
}

TEST(FormatLoadSection, CommentsAboveTheSectionAndAboveTheUncertainty) {
  LoadSection s = tilted_cylinder();
  s.comment = "from a test\n  indented line";
  s.uncertainty_comment = "three sigma";
  const std::string text = format_load_section(s);
  EXPECT_EQ(text.rfind("# from a test\n#   indented line\nload:\n  mass: 2.3  # kg\n", 0), 0u)
      << text;
  EXPECT_NE(text.find("\n  # three sigma\n  uncertainty:\n    relative: 0.015\n    absolute: ["),
            std::string::npos)
      << text;
  EXPECT_NO_THROW(parse_config(text, "commented"));
  s.comment.clear();
  s.uncertainty_comment.clear();
  EXPECT_EQ(format_load_section(s).rfind("load:\n", 0), 0u);
}

TEST(WriteText, ReplacesTheFileAndNamesAPathItCannotWrite) {
  const std::string path = test::temp_path("config_writer_test", "out.yaml");
  write_text(path, "a longer first text\n");
  write_text(path, "load:\n");
  std::ifstream in(path, std::ios::binary);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "load:\n");
  std::remove(path.c_str());
  try {
    write_text("/nonexistent_folder/x.yaml", "load:\n");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent_folder/x.yaml: cannot write");
  }
}

}  // namespace
}  // namespace loadcomp::io
