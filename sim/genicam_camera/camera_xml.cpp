#include "sim/genicam_camera/camera_xml.hpp"

#include <cstdio>

#include "sim/genicam_camera/camera_registers.hpp"

namespace ovicut::sim {
namespace {

std::string hex(std::uint32_t a) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%x", a);
  return b;
}

std::string int_reg(const std::string& name, std::uint32_t addr, const char* access) {
  return "<IntReg Name=\"" + name + "\" NameSpace=\"Custom\"><Address>" + hex(addr) +
         "</Address><Length>4</Length><AccessMode>" + access +
         "</AccessMode><pPort>Device</pPort><Sign>Unsigned</Sign><Endianess>BigEndian</Endianess></IntReg>\n";
}

std::string float_reg(const std::string& name, std::uint32_t addr, const std::string& unit, const std::string& tip,
                      const char* name_space = "Standard") {
  return "<FloatReg Name=\"" + name + "\" NameSpace=\"" + name_space + "\"><ToolTip>" + tip + "</ToolTip><Address>" +
         hex(addr) +
         "</Address><Length>8</Length><AccessMode>RO</AccessMode><pPort>Device</pPort>"
         "<Endianess>BigEndian</Endianess><Unit>" +
         unit + "</Unit></FloatReg>\n";
}

// A float that is `reg` while the pixel format is Coord3D_C16, `other` otherwise.
std::string per_format(const std::string& name, const std::string& reg, const std::string& other,
                       const std::string& unit, const std::string& tip) {
  return "<SwissKnife Name=\"" + name + "\" NameSpace=\"Standard\"><ToolTip>" + tip +
         "</ToolTip><pVariable Name=\"PF\">PixelFormatReg</pVariable><pVariable Name=\"V\">" + reg +
         "</pVariable><Formula>(PF = 17825976) ? V : " + other + "</Formula><Unit>" + unit + "</Unit></SwissKnife>\n";
}

std::string integer(const std::string& name, const std::string& reg, const std::string& extra = "") {
  return "<Integer Name=\"" + name + "\" NameSpace=\"Standard\"><pValue>" + reg + "</pValue>" + extra + "</Integer>\n";
}

std::string enumeration(const std::string& name, const std::string& entries, const std::string& value_node) {
  return "<Enumeration Name=\"" + name + "\" NameSpace=\"Standard\">" + entries + "<pValue>" + value_node +
         "</pValue></Enumeration>\n";
}

std::string entry(const std::string& name, std::uint32_t value) {
  return "<EnumEntry Name=\"" + name + "\" NameSpace=\"Standard\"><Value>" + std::to_string(value) +
         "</Value></EnumEntry>";
}

std::string command(const std::string& name, const std::string& reg, int value) {
  return "<Command Name=\"" + name + "\" NameSpace=\"Standard\"><pValue>" + reg + "</pValue><CommandValue>" +
         std::to_string(value) + "</CommandValue></Command>\n";
}

std::string string_reg(const std::string& name, std::uint32_t addr, int len) {
  return "<StringReg Name=\"" + name + "\" NameSpace=\"Standard\"><Address>" + hex(addr) + "</Address><Length>" +
         std::to_string(len) + "</Length><AccessMode>RO</AccessMode><pPort>Device</pPort></StringReg>\n";
}

std::string category(const std::string& name, std::initializer_list<const char*> features) {
  std::string s = "<Category Name=\"" + name + "\" NameSpace=\"Standard\">";
  for (const char* f : features) s += std::string("<pFeature>") + f + "</pFeature>";
  return s + "</Category>\n";
}

}  // namespace

std::string genicam_camera_xml(std::uint32_t sensor_width, std::uint32_t sensor_height) {
  namespace r = genicam_regs;
  std::string x =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<RegisterDescription ModelName=\"Ovicut3D\" VendorName=\"ovicut\" StandardNameSpace=\"None\" "
      "SchemaMajorVersion=\"1\" SchemaMinorVersion=\"0\" SchemaSubMinorVersion=\"1\" MajorVersion=\"1\" "
      "MinorVersion=\"0\" SubMinorVersion=\"0\" ToolTip=\"ovicut GigE Vision 3D camera simulator\" "
      "ProductGuid=\"0\" VersionGuid=\"0\" xmlns=\"http://www.genicam.org/GenApi/Version_1_0\" "
      "xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
      "xsi:schemaLocation=\"http://www.genicam.org/GenApi/Version_1_0 GenApiSchema.xsd\">\n";
  x += category(
      "Root", {"DeviceControl", "ImageFormatControl", "AcquisitionControl", "Scan3dControl", "TransportLayerControl"});
  // Device control: the GigE Vision bootstrap strings the fake camera fills.
  x += category("DeviceControl",
                {"DeviceVendorName", "DeviceModelName", "DeviceVersion", "DeviceSerialNumber", "DeviceID"});
  x += string_reg("DeviceVendorName", 0x48, 32) + string_reg("DeviceModelName", 0x68, 32) +
       string_reg("DeviceVersion", 0x88, 32) + string_reg("DeviceSerialNumber", 0xd8, 16) +
       string_reg("DeviceID", 0xd8, 16);
  // Image format: the sensor is the scanner's pixel grid; no binning, no ROI.
  x += category("ImageFormatControl", {"SensorWidth", "SensorHeight", "Width", "Height", "PixelFormat"});
  x += integer("SensorWidth", "SensorWidthReg") + int_reg("SensorWidthReg", 0x11c, "RO");
  x += integer("SensorHeight", "SensorHeightReg") + int_reg("SensorHeightReg", 0x118, "RO");
  x += integer("Width", "WidthReg", "<Min>1</Min><Max>" + std::to_string(sensor_width) + "</Max><Inc>1</Inc>") +
       int_reg("WidthReg", 0x100, "RW");
  x += integer("Height", "HeightReg", "<Min>1</Min><Max>" + std::to_string(sensor_height) + "</Max><Inc>1</Inc>") +
       int_reg("HeightReg", 0x104, "RW");
  x += enumeration("PixelFormat", entry("Coord3D_ABC32f", 0x026000C0u) + entry("Coord3D_C16", 0x011000B8u),
                   "PixelFormatReg") +
       int_reg("PixelFormatReg", 0x128, "RW");
  // Acquisition with a software trigger on FrameStart.
  x += category("AcquisitionControl",
                {"AcquisitionMode", "AcquisitionStart", "AcquisitionStop", "TriggerSelector", "TriggerMode",
                 "TriggerSource", "TriggerActivation", "TriggerSoftware", "ExposureTime"});
  x += enumeration("AcquisitionMode", entry("Continuous", 1) + entry("SingleFrame", 2), "AcquisitionModeReg") +
       int_reg("AcquisitionModeReg", 0x12c, "RW");
  x += command("AcquisitionStart", "AcquisitionCommandReg", 1) +
       command("AcquisitionStop", "AcquisitionCommandReg", 0) + int_reg("AcquisitionCommandReg", 0x124, "WO");
  x += enumeration("TriggerSelector", entry("FrameStart", 0), "TriggerSelectorValue") +
       "<Integer Name=\"TriggerSelectorValue\" NameSpace=\"Custom\"><Value>0</Value></Integer>\n";
  x += enumeration("TriggerMode", entry("Off", 0) + entry("On", 1), "TriggerModeReg") +
       int_reg("TriggerModeReg", 0x300, "RW");
  x += enumeration("TriggerSource", entry("Line0", 0) + entry("Software", 1), "TriggerSourceReg") +
       int_reg("TriggerSourceReg", 0x304, "RW");
  x += enumeration("TriggerActivation", entry("RisingEdge", 0), "TriggerActivationReg") +
       int_reg("TriggerActivationReg", 0x308, "RW");
  x += command("TriggerSoftware", "TriggerSoftwareReg", 1) + int_reg("TriggerSoftwareReg", 0x30c, "WO");
  x += "<Float Name=\"ExposureTime\" NameSpace=\"Standard\"><pValue>ExposureTimeConverter</pValue>"
       "<Min>10.0</Min><Max>1000000.0</Max><Unit>us</Unit></Float>\n"
       "<Converter Name=\"ExposureTimeConverter\" NameSpace=\"Custom\"><FormulaTo>FROM</FormulaTo>"
       "<FormulaFrom>TO</FormulaFrom><pValue>ExposureTimeReg</pValue></Converter>\n" +
       int_reg("ExposureTimeReg", 0x120, "RW");
  // SFNC 3D: millimetres, one scale and offset for every coordinate.
  x += category("Scan3dControl", {"Scan3dDistanceUnit", "Scan3dCoordinateSelector", "Scan3dCoordinateScale",
                                  "Scan3dCoordinateOffset", "Scan3dInvalidDataFlag", "Scan3dInvalidDataValue",
                                  "Scan3dFocalLength", "Scan3dPrincipalPointU", "Scan3dPrincipalPointV"});
  x += enumeration("Scan3dDistanceUnit", entry("Millimeter", 0), "Scan3dDistanceUnitValue") +
       "<Integer Name=\"Scan3dDistanceUnitValue\" NameSpace=\"Custom\"><Value>0</Value></Integer>\n";
  x += enumeration("Scan3dCoordinateSelector",
                   entry("CoordinateA", 0) + entry("CoordinateB", 1) + entry("CoordinateC", 2),
                   "Scan3dCoordinateSelectorReg") +
       int_reg("Scan3dCoordinateSelectorReg", r::kCoordSelector, "RW");
  // Scale and offset as SFNC has them: of the current output, so 1 and 0 for
  // the float points of Coord3D_ABC32f, the range image's for Coord3D_C16.
  x += per_format("Scan3dCoordinateScale", "C16ScaleReg", "1", "mm", "mm per count of the selected coordinate") +
       float_reg("C16ScaleReg", r::kScale, "mm", "C16 scale", "Custom");
  x += per_format("Scan3dCoordinateOffset", "C16OffsetReg", "0", "mm", "mm at count 0 of the selected coordinate") +
       float_reg("C16OffsetReg", r::kOffset, "mm", "C16 offset", "Custom");
  x += float_reg("Scan3dFocalLength", r::kFocalLength, "px", "pinhole focal length in pixels");
  x += float_reg("Scan3dPrincipalPointU", r::kPrincipalU, "px", "optical axis, column");
  x += float_reg("Scan3dPrincipalPointV", r::kPrincipalV, "px", "optical axis, row");
  x += float_reg("Scan3dInvalidDataValue", r::kInvalidValue, "", "raw C of a pixel without a point");
  x += "<Boolean Name=\"Scan3dInvalidDataFlag\" NameSpace=\"Standard\"><pValue>Scan3dInvalidDataFlagReg</pValue>"
       "<OnValue>1</OnValue><OffValue>0</OffValue></Boolean>\n" +
       int_reg("Scan3dInvalidDataFlagReg", r::kInvalidFlag, "RO");
  x += category("TransportLayerControl", {"PayloadSize"});
  x += "<IntSwissKnife Name=\"PayloadSize\" NameSpace=\"Standard\"><pVariable Name=\"W\">Width</pVariable>"
       "<pVariable Name=\"H\">Height</pVariable><pVariable Name=\"PF\">PixelFormatReg</pVariable>"
       "<Formula>W * H * ((PF&gt;&gt;16)&amp;0xFF) / 8</Formula></IntSwissKnife>\n"
       "<Integer Name=\"TLParamsLocked\"><Visibility>Invisible</Visibility><Value>0</Value><Min>0</Min><Max>1</Max>"
       "</Integer>\n"
       "<Port Name=\"Device\" NameSpace=\"Standard\"></Port>\n"
       "</RegisterDescription>\n";
  return x;
}

}  // namespace ovicut::sim
