# An output folder that cannot be used, and output files that cannot be written, are errors with the
# folder's or the file's name, never a crash or a silent exit 0:
#  - --out a regular file, under /proc, or a 5,000-character name: exit 2 naming the folder, found before
#    the specimen is built (a scenario whose specimen cannot be generated still gets the --out error);
#  - summary.json, history.csv, particles.csv or chips.csv (a cut's) made impossible to write by a folder of
#    that name in OUT: a non-zero exit and the file's name.
#   cmake -DEXE=<rockdem> -DSCENARIO=<small run.toml> -DCUT=<small cut.toml> -DSPECIMEN_ERROR=<bad specimen.toml>
#         -DOUT=<dir> -P check_output_folder.cmake
foreach(v EXE SCENARIO CUT SPECIMEN_ERROR OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_output_folder.cmake: -D${v}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")

# rockdem run <scenario> --out <folder> ...: fails unless the exit code is `want_rc` (or non-zero for "nonzero")
# and stderr matches `want_err`.
function(expect_failure name scenario folder want_rc want_err)
  execute_process(COMMAND "${EXE}" run "${scenario}" --out "${folder}" --quiet ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(report "${name}: exit code ${rc}\nstderr: ${err}\nstdout: ${out}")
  if(want_rc STREQUAL "nonzero")
    if(rc STREQUAL "0")
      message(FATAL_ERROR "expected a non-zero exit code\n${report}")
    endif()
  elseif(NOT rc STREQUAL want_rc)
    message(FATAL_ERROR "expected exit code ${want_rc}\n${report}")
  endif()
  if(NOT err MATCHES "${want_err}")
    message(FATAL_ERROR "stderr does not match '${want_err}'\n${report}")
  endif()
  message(STATUS "ok: ${name}: exit code ${rc}, ${err}")
endfunction()

# --out a regular file, a folder under /proc, a name of 5,000 characters.
file(WRITE "${OUT}/a_file" "not a folder\n")
expect_failure("--out a file" "${SCENARIO}" "${OUT}/a_file" 2 "^error: [^\n]*a_file: --out: cannot create the output folder")
expect_failure("--out a folder inside a file" "${SCENARIO}" "${OUT}/a_file/run" 2 "^error: [^\n]*a_file/run: --out: cannot create the output folder")
expect_failure("--out under /proc" "${SCENARIO}" "/proc/x" 2 "^error: /proc/x: --out: cannot create the output folder")
string(REPEAT "n" 5000 long_name)
expect_failure("--out a 5000-character name" "${SCENARIO}" "${OUT}/${long_name}" 2 "^error: [^\n]*nnnn: --out: cannot create the output folder: File name too long")
# Checked before the specimen is built: the specimen's own error does not come first.
expect_failure("--out before the specimen" "${SPECIMEN_ERROR}" "${OUT}/a_file" 2 "^error: [^\n]*a_file: --out: cannot create")

# An output file that cannot be written: a folder of its name in OUT.
foreach(file summary.json history.csv particles.csv)
  set(folder "${OUT}/blocked_${file}")
  file(MAKE_DIRECTORY "${folder}/${file}")
  expect_failure("${file} a folder" "${SCENARIO}" "${folder}" nonzero "cannot write [^\n]*blocked_${file}/${file}: Is a directory"
                 --set simulation.steps=20)
endforeach()
file(MAKE_DIRECTORY "${OUT}/blocked_chips/chips.csv")
expect_failure("chips.csv a folder" "${CUT}" "${OUT}/blocked_chips" nonzero "cannot write [^\n]*blocked_chips/chips.csv: Is a directory"
               --set simulation.steps=20)
