#pragma once
// Writes one carcass's scans as the `--scans DIR` folder of spec
// interfaces.md: DIR/poses.csv (a '#' comment header, then one line per
// scan: its file name and the 16 numbers of A_i row-major, comma-separated,
// shortest round-trip decimal) and DIR/<name>.ply (or .xyz), the cloud in {S}.
//
// Atomic: everything is written into a sibling temporary folder
// (DIR.tmp-<pid>), which is then renamed to DIR; an existing DIR is moved
// aside first and removed after. On any error the temporary folder is removed,
// DIR is left as it was, and the message names the file.
#include <string>

#include "algo/base/expected.hpp"
#include "sim/scanner/scan_set.hpp"

namespace ovicut::sim {

// PlyBinary: binary_little_endian, float x y z. PlyAscii: ascii, float x y z
// (shortest round-trip decimals). Xyz: three numbers a line.
enum class ScanFileFormat { PlyBinary, PlyAscii, Xyz };

// The file name of scan i in the folder: names[i] + ".ply" or ".xyz".
std::string scan_file_name(const std::string& name, ScanFileFormat f);

Expected<void, std::string> write_scan_folder(const std::string& dir, const ScanSet& set, ScanFileFormat format);

}  // namespace ovicut::sim
