# Fails unless the files under include/ are exactly FMCWNET_PUBLIC_HEADERS (passed comma-separated
# as LISTED): a header added to include/ must be listed (it ships) or moved to src/ (internal).
cmake_minimum_required(VERSION 3.18)
string(REPLACE "," ";" listed "${LISTED}")
file(
  GLOB_RECURSE present
  RELATIVE "${SOURCE_DIR}"
  "${SOURCE_DIR}/include/*")
set(problems "")
foreach(f ${present})
  if(NOT f IN_LIST listed)
    string(
      APPEND problems
      "\n  ${f}: under include/ but not in FMCWNET_PUBLIC_HEADERS (list it, or move it to src/)")
  endif()
endforeach()
foreach(f ${listed})
  if(NOT f IN_LIST present)
    string(APPEND problems "\n  ${f}: listed in FMCWNET_PUBLIC_HEADERS but missing")
  endif()
endforeach()
if(problems)
  message(FATAL_ERROR "public headers:${problems}")
endif()
