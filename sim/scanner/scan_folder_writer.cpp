#include "sim/scanner/scan_folder_writer.hpp"

#include <unistd.h>

#include <bit>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <vector>

namespace ovicut::sim {
namespace fs = std::filesystem;
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

template <typename T>
void append_number(std::string& s, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

Expected<void, std::string> write_file(const fs::path& path, const std::string& head, const std::vector<char>& body) {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) return unexpected(path.string() + ": cannot create: " + std::strerror(errno));
  bool ok = std::fwrite(head.data(), 1, head.size(), f.get()) == head.size();
  ok = ok && (body.empty() || std::fwrite(body.data(), 1, body.size(), f.get()) == body.size());
  ok = ok && std::fflush(f.get()) == 0;
  std::FILE* raw = f.release();
  ok = (std::fclose(raw) == 0) && ok;
  if (!ok) return unexpected(path.string() + ": write failed: " + std::strerror(errno));
  return {};
}

Expected<void, std::string> write_cloud(const fs::path& path, const cloud::PointCloud& c, ScanFileFormat f) {
  std::string head;
  std::vector<char> body;
  const auto pts = c.points();
  if (f != ScanFileFormat::Xyz) {
    head = std::string("ply\nformat ") + (f == ScanFileFormat::PlyBinary ? "binary_little_endian" : "ascii") +
           " 1.0\ncomment ovicut simulated scan, frame S, mm\nelement vertex " + std::to_string(pts.size()) +
           "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  }
  if (f == ScanFileFormat::PlyBinary) {
    body.resize(pts.size() * 12);
    char* out = body.data();
    for (const auto& p : pts) {
      for (int k = 0; k < 3; ++k) {
        auto bits = std::bit_cast<std::uint32_t>(p[k]);
        if constexpr (std::endian::native == std::endian::big) bits = __builtin_bswap32(bits);
        std::memcpy(out, &bits, 4);
        out += 4;
      }
    }
  } else {
    std::string text;
    text.reserve(pts.size() * 30);
    for (const auto& p : pts) {
      append_number(text, p.x());
      text += ' ';
      append_number(text, p.y());
      text += ' ';
      append_number(text, p.z());
      text += '\n';
    }
    body.assign(text.begin(), text.end());
  }
  return write_file(path, head, body);
}

Expected<void, std::string> write_all(const fs::path& tmp, const ScanSet& set, ScanFileFormat format) {
  std::string csv =
      "# ovicut scan folder: file, then A_i = {O1}->{E1} (flange pose reported at the scan),\n"
      "# 16 numbers row-major, mm\n";
  for (std::size_t i = 0; i < set.clouds.size(); ++i) {
    const std::string file = scan_file_name(set.names[i], format);
    auto r = write_cloud(tmp / file, set.clouds[i], format);
    if (!r) return r;
    csv += file;
    const Mat4 m = set.flange[i].matrix();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        csv += ',';
        append_number(csv, m(a, b));
      }
    csv += '\n';
  }
  return write_file(tmp / "poses.csv", csv, {});
}

}  // namespace

std::string scan_file_name(const std::string& name, ScanFileFormat f) {
  return name + (f == ScanFileFormat::Xyz ? ".xyz" : ".ply");
}

Expected<void, std::string> write_scan_folder(const std::string& dir, const ScanSet& set, ScanFileFormat format) {
  if (set.names.size() != set.clouds.size() || set.flange.size() != set.clouds.size())
    return unexpected(dir + ": scan set is inconsistent (clouds, flange poses and names differ in number)");
  std::error_code ec;
  fs::path target = fs::path(dir).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) return unexpected(parent.string() + ": cannot create folder: " + ec.message());
  // (built by append: GCC 12 warns falsely on "literal" + std::string here)
  std::string tmp_name = target.string(), old_name = target.string();
  tmp_name.append(".tmp-").append(std::to_string(::getpid()));
  old_name.append(".old-").append(std::to_string(::getpid()));
  const fs::path tmp = tmp_name, old = old_name;
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec) || ec) return unexpected(tmp.string() + ": cannot create folder: " + ec.message());
  if (auto r = write_all(tmp, set, format); !r) {
    fs::remove_all(tmp, ec);
    return r;
  }
  const bool had = fs::exists(target, ec);
  if (had) {
    fs::rename(target, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      return unexpected(target.string() + ": cannot move the old folder aside");
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    const std::string msg = target.string() + ": cannot rename the new folder into place: " + ec.message();
    if (had) fs::rename(old, target, ec);
    fs::remove_all(tmp, ec);
    return unexpected(msg);
  }
  if (had) fs::remove_all(old, ec);
  return {};
}

}  // namespace ovicut::sim
