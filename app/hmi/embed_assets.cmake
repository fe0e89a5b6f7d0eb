# cmake -DOUT=file.cpp -DDIR=assets -P embed_assets.cmake: every file of DIR
# as a byte array and a table find_hmi_asset() searches (hmi_assets.hpp).
file(GLOB files RELATIVE ${DIR} ${DIR}/*)
list(SORT files)
set(arrays "")
set(table "")
set(i 0)
foreach(f IN LISTS files)
  file(READ ${DIR}/${f} hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(LENGTH "${hex}" n)
  math(EXPR n "${n} / 2")
  set(mime "application/octet-stream")
  if(f MATCHES "\\.html$")
    set(mime "text/html; charset=utf-8")
  elseif(f MATCHES "\\.css$")
    set(mime "text/css; charset=utf-8")
  elseif(f MATCHES "\\.js$")
    set(mime "text/javascript; charset=utf-8")
  elseif(f MATCHES "\\.svg$")
    set(mime "image/svg+xml")
  endif()
  string(APPEND arrays "const unsigned char a${i}[] = {${bytes}0};\n")
  string(APPEND table "    {\"/${f}\", \"${mime}\", a${i}, ${n}},\n")
  math(EXPR i "${i} + 1")
endforeach()
file(WRITE ${OUT}.tmp "// Generated from app/hmi/assets/ by embed_assets.cmake; do not edit.
#include \"app/hmi/hmi_assets.hpp\"

namespace ovicut::hmi {
namespace {
${arrays}const HmiAsset kAssets[] = {
${table}};
}  // namespace

const HmiAsset* find_hmi_asset(std::string_view path) {
  for (const HmiAsset& a : kAssets)
    if (path == a.path) return &a;
  return nullptr;
}

}  // namespace ovicut::hmi
")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
