# Warnings are errors, for every target of ours.
add_library(ovicut_warnings INTERFACE)
target_compile_options(ovicut_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror)

add_library(ovicut_sanitize INTERFACE)
if(OVICUT_SANITIZE)
  target_compile_options(ovicut_sanitize INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ovicut_sanitize INTERFACE -fsanitize=address,undefined)
  target_compile_definitions(ovicut_sanitize INTERFACE OVICUT_SANITIZED=1)
endif()
