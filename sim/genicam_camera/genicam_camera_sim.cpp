#include "sim/genicam_camera/genicam_camera_sim.hpp"

#include <arv.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "sim/genicam_camera/camera_registers.hpp"
#include "sim/genicam_camera/camera_xml.hpp"
#include "sim/scanner/scanner_model.hpp"

namespace ovicut::sim {
namespace {

constexpr std::uint32_t kAbc = 0x026000C0u, kC16 = 0x011000B8u;

void write_u32(ArvFakeCamera* c, std::uint32_t addr, std::uint32_t v) { arv_fake_camera_write_register(c, addr, v); }

void write_f64(ArvFakeCamera* c, std::uint32_t addr, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  bits = GUINT64_TO_BE(bits);
  arv_fake_camera_write_memory(c, addr, 8, &bits);
}

}  // namespace

GenicamCameraOptions camera_options_for(const config::ScannerConfig& scanner, const config::SimConfig& sim) {
  const ScannerModel model(scanner, sim);
  const double step = std::max(sim.point_spacing_mm, 1e-3) / std::max(scanner.working_distance_mm, 1.0);
  GenicamCameraOptions o;
  o.focal_length_px = 1.0 / step;
  const double half_h = std::tan(0.5 * model.columns() * step), half_v = std::tan(0.5 * model.rows() * step);
  o.width = static_cast<std::uint32_t>(std::ceil(2 * half_h * o.focal_length_px)) + 1;
  o.height = static_cast<std::uint32_t>(std::ceil(2 * half_v * o.focal_length_px)) + 1;
  o.principal_u_px = 0.5 * (o.width - 1);
  o.principal_v_px = 0.5 * (o.height - 1);
  o.offset_mm = scanner.range_min_mm - 10;
  o.scale_mm = (scanner.range_max_mm + 10 - o.offset_mm) / 65000.0;
  return o;
}

GenicamCameraSim::GenicamCameraSim(GenicamCameraOptions options, CloudSource source)
    : opt_(std::move(options)), source_(std::move(source)) {}

GenicamCameraSim::~GenicamCameraSim() { stop(); }

bool GenicamCameraSim::start(std::string* error) {
  if (camera_ != nullptr) return true;
  char path[] = "/tmp/ovicut-genicam-XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) {
    *error = "cannot make a temporary file for the GenICam XML";
    return false;
  }
  const std::string xml = genicam_camera_xml(opt_.width, opt_.height);
  const bool written = write(fd, xml.data(), xml.size()) == static_cast<ssize_t>(xml.size());
  close(fd);
  ArvGvFakeCamera* gv =
      written ? arv_gv_fake_camera_new_full(opt_.interface.c_str(), opt_.serial.c_str(), path) : nullptr;
  unlink(path);  // read at construction
  if (gv == nullptr || !arv_gv_fake_camera_is_running(gv)) {
    if (gv != nullptr) g_object_unref(gv);
    *error = "the GigE Vision camera does not run on " + opt_.interface +
             " (an address of a local interface, GVCP port 3956 free?)";
    return false;
  }
  ArvFakeCamera* cam = arv_gv_fake_camera_get_fake_camera(gv);
  namespace r = genicam_regs;
  write_u32(cam, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, opt_.width);
  write_u32(cam, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, opt_.height);
  write_u32(cam, ARV_FAKE_CAMERA_REGISTER_WIDTH, opt_.width);
  write_u32(cam, ARV_FAKE_CAMERA_REGISTER_HEIGHT, opt_.height);
  write_u32(cam, ARV_FAKE_CAMERA_REGISTER_PIXEL_FORMAT, opt_.pixel_format);
  write_f64(cam, r::kScale, opt_.scale_mm);
  write_f64(cam, r::kOffset, opt_.offset_mm);
  write_f64(cam, r::kFocalLength, opt_.focal_length_px);
  write_f64(cam, r::kPrincipalU, opt_.principal_u_px);
  write_f64(cam, r::kPrincipalV, opt_.principal_v_px);
  write_f64(cam, r::kInvalidValue, 0.0);
  write_u32(cam, r::kInvalidFlag, 1);
  write_u32(cam, r::kCoordSelector, 2);
  // A software trigger is looked at this often by the fake camera's thread.
  arv_fake_camera_set_trigger_frequency(cam, 200.0);
  arv_fake_camera_set_fill_pattern(
      cam,
      [](ArvBuffer* b, void* self, guint32, guint32, ArvPixelFormat pf) {
        GenicamCameraSim::fill(b, self, static_cast<std::uint32_t>(pf));
      },
      this);
  camera_ = gv;
  return true;
}

void GenicamCameraSim::stop() {
  if (camera_ == nullptr) return;
  g_object_unref(static_cast<ArvGvFakeCamera*>(camera_));  // joins its thread
  camera_ = nullptr;
}

void GenicamCameraSim::set_lost_packet_ratio(double ratio) {
  if (camera_ != nullptr) g_object_set(camera_, "gvsp-lost-ratio", ratio, nullptr);
}

void GenicamCameraSim::fill(void* buffer, void* self_ptr, std::uint32_t pixel_format) {
  auto* self = static_cast<GenicamCameraSim*>(self_ptr);
  auto* b = static_cast<ArvBuffer*>(buffer);
  const auto w = static_cast<std::size_t>(arv_buffer_get_image_width(b));
  const auto h = static_cast<std::size_t>(arv_buffer_get_image_height(b));
  const std::size_t bpp = pixel_format == kAbc ? 12 : pixel_format == kC16 ? 2 : 0;
  if (bpp == 0 || w != self->opt_.width || h != self->opt_.height) return;  // sent as it is
  // The fake camera allocated the buffer at the payload size of the registers
  // and sends its bytes from arv_buffer_get_data's pointer.
  auto* data = static_cast<std::byte*>(const_cast<void*>(arv_buffer_get_data(b, nullptr)));
  self->points_.clear();
  if (self->source_) self->source_(self->frames_.load(), self->points_);
  self->encode(self->points_, pixel_format, data, w * h * bpp);
  ++self->frames_;
}

void GenicamCameraSim::encode(const std::vector<cloud::Point>& points, std::uint32_t pixel_format, std::byte* data,
                              std::size_t size) {
  const std::size_t w = opt_.width, h = opt_.height, n = w * h;
  const bool abc = pixel_format == kAbc;
  if (size != n * (abc ? 12 : 2)) return;
  std::memset(data, 0, size);  // invalid everywhere (C = 0)
  zbuf_.assign(n, std::numeric_limits<float>::infinity());
  for (const auto& p : points) {
    if (!(p.z() > 0)) continue;
    const double u = opt_.focal_length_px * p.x() / p.z() + opt_.principal_u_px;
    const double v = opt_.focal_length_px * p.y() / p.z() + opt_.principal_v_px;
    const long col = std::lround(u), row = std::lround(v);
    if (col < 0 || row < 0 || col >= static_cast<long>(w) || row >= static_cast<long>(h)) continue;
    const std::size_t i = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(col);
    if (p.z() >= zbuf_[i]) continue;
    zbuf_[i] = p.z();
    if (abc) {
      const float xyz[3] = {p.x(), p.y(), p.z()};
      std::memcpy(data + i * 12, xyz, 12);
    } else {
      // The depth of the point, quantised; the client re-projects it on the
      // pixel centre's ray (so x, y move by up to half a pixel).
      const double c = std::round((p.z() - opt_.offset_mm) / opt_.scale_mm);
      if (c < 1 || c > 65535) continue;
      const auto raw = static_cast<std::uint16_t>(c);
      std::memcpy(data + i * 2, &raw, 2);
    }
  }
}

}  // namespace ovicut::sim
