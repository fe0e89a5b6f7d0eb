#include "sim/calib/sample_file_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace ovicut::sim {

std::string write_sample_file(const std::string& path, calib::SampleSpan samples, const std::string& comment) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return path + ": cannot write: " + std::strerror(errno);
  std::istringstream lines(comment);
  for (std::string l; std::getline(lines, l);) std::fprintf(f, "# %s\n", l.c_str());
  for (const calib::Sample& s : samples) {
    const Pose* p[3] = {&s.A, &s.B, &s.C};
    bool first = true;
    for (const Pose* q : p) {
      const Mat4 m = q->matrix();
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
          std::fprintf(f, first ? "%.17g" : ",%.17g", m(r, c));
          first = false;
        }
    }
    std::fputc('\n', f);
  }
  const bool ok = std::fflush(f) == 0 && !std::ferror(f);
  if (std::fclose(f) != 0 || !ok) return path + ": write failed";
  return {};
}

}  // namespace ovicut::sim
