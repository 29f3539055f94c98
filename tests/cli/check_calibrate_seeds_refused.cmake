# `rockdem calibrate --seeds 0` is refused with exit code 2 and the allowed values, before anything runs (no
# output folder is made).
#   cmake -DEXE=<rockdem> -DOUT=<dir> -P check_calibrate_seeds_refused.cmake
foreach(v EXE OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_calibrate_seeds_refused.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${EXE}" calibrate --youngs-modulus 14e9 --compressive-strength 60e6 --tensile-strength 10e6
                        --seeds 0 --out "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "2" OR NOT err MATCHES "--seeds: '0' is neither auto nor an integer in \\[1, 100\\]")
  message(FATAL_ERROR "expected exit code 2 and the allowed values\nexit code: ${rc}\nstderr: ${err}\nstdout: ${out}")
endif()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "a refused calibration made its output folder ${OUT}")
endif()
message(STATUS "ok: exit code 2, ${err}")
