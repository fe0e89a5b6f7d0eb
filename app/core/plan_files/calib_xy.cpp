#include "app/core/plan_files/calib_xy.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

namespace ovicut::app {
namespace {

std::size_t line_of(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  return line;
}

std::size_t line_of_key(const std::string& text, const char* key) {
  const std::size_t at = text.find(std::string("\"") + key + "\"");
  return at == std::string::npos ? 1 : line_of(text, at);
}

}  // namespace

Expected<CalibXY, FileError> parse_calib_xy(const std::string& text, const std::string& name) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return unexpected(
        FileError{name + ":" + std::to_string(line_of(text, e.byte == 0 ? 0 : e.byte - 1)) + ": JSON syntax error"});
  }
  if (!j.is_object()) return unexpected(FileError{name + ":1: expected a JSON object"});
  CalibXY out;
  for (const char* key : {"X", "Y"}) {
    const std::size_t ln = line_of_key(text, key);
    auto fail = [&](const std::string& what) {
      return unexpected(FileError{name + ":" + std::to_string(ln) + ": " + key + ": " + what});
    };
    if (!j.contains(key)) return fail("missing");
    const auto& m = j[key];
    if (!m.is_array() || m.size() != 4) return fail("expected a 4x4 matrix (4 rows of 4 numbers)");
    Mat4 M;
    for (std::size_t r = 0; r < 4; ++r) {
      if (!m[r].is_array() || m[r].size() != 4) return fail("expected a 4x4 matrix (4 rows of 4 numbers)");
      for (std::size_t c = 0; c < 4; ++c) {
        if (!m[r][c].is_number()) return fail("expected numbers");
        M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = m[r][c].get<double>();
      }
    }
    if (!M.allFinite()) return fail("not finite");
    if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      return fail("last row must be 0 0 0 1");
    Mat3 R = M.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-3 || std::abs(R.determinant() - 1) > 1e-3)
      return fail("rotation not orthonormal with determinant +1");
    Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();
    (key[0] == 'X' ? out.X : out.Y) = Pose{R, M.topRightCorner<3, 1>()};
  }
  return out;
}

Expected<CalibXY, FileError> read_calib_xy(const std::string& path) {
  std::vector<char> buf;
  auto r = read_file_bytes(path, buf);
  if (!r) return unexpected(r.error());
  return parse_calib_xy(std::string(buf.data(), buf.size()), path);
}

}  // namespace ovicut::app
