# Runs pcl_sq_render in a controlled environment and checks its exit status and output (ctest helper).
#   cmake -DTOOL=<pcl_sq_render> -DWORK_DIR=<scratch dir> -DMODE=<mode> -P render_tool_check.cmake
# Modes:
#   no_display     DISPLAY unset, PCL_SQ_RENDER_NO_XVFB=1: must exit 1 with a message (no crash, no output file)
#   no_xvfb        DISPLAY unset, xvfb-run not on PATH: must exit 1 telling what to install
#   bad_input      missing file, malformed PCD, non-superquadric sq.pcd, output = input, bad option: exit 1 each
#   xvfb_fallback  DISPLAY unset: must re-run itself under xvfb-run and write the PNG (exit 0)
foreach(var TOOL WORK_DIR MODE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "render_tool_check.cmake: -D${var}=... is required")
  endif()
endforeach()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(cloud "${WORK_DIR}/cloud.pcd")
set(parts "${WORK_DIR}/parts.pcd")
set(out "${WORK_DIR}/out.png")
file(WRITE "${cloud}" "# .PCD v0.7 - Point Cloud Data file format
VERSION 0.7
FIELDS x y z label
SIZE 4 4 4 4
TYPE F F F U
COUNT 1 1 1 1
WIDTH 6
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 6
DATA ascii
-0.2 0 1.8 1
-0.1 0.05 1.8 1
0.2 0 2.2 2
0.25 0.05 2.2 2
0 0.3 2.5 0
0.1 -0.3 2.5 0
")
file(WRITE "${parts}" "# .PCD v0.7 - Point Cloud Data file format
VERSION 0.7
FIELDS x y z a1 a2 a3 e1 e2 phi theta psi label support fit_error model_type
SIZE 4 4 4 4 4 4 4 4 4 4 4 4 4 4 4
TYPE F F F F F F F F F F F U U F U
COUNT 1 1 1 1 1 1 1 1 1 1 1 1 1 1 1
WIDTH 2
HEIGHT 1
VIEWPOINT 0 0 0 1 0 0 0
POINTS 2
DATA ascii
-0.15 0 2 0.1 0.1 0.2 0.5 1 0 0 0 1 2 0 0
0.22 0 2.3 0.1 0.15 0.1 1 0.3 0.3 0.5 0 2 2 0 0
")
file(WRITE "${WORK_DIR}/garbage.pcd" "this is not a PCD file\n")

# run_tool(<expected exit status> <regex the output must match> <env changes...> -- <tool args...>)
# Environment changes are NAME=VALUE or --unset=NAME. They are applied to this script's own environment, which
# the tool inherits, rather than through `cmake -E env`: that would turn a crash of the tool into exit status 1,
# whereas execute_process reports it as a signal name ("Segmentation fault", ...), which fails the check.
function(run_tool expected regex)
  set(tool_args)
  set(in_tool FALSE)
  set(changed)
  foreach(arg IN LISTS ARGN)
    if(arg STREQUAL "--")
      set(in_tool TRUE)
    elseif(in_tool)
      list(APPEND tool_args "${arg}")
    elseif(arg MATCHES "^--unset=(.+)$")
      list(APPEND changed "${CMAKE_MATCH_1}")
      unset(ENV{${CMAKE_MATCH_1}})
    elseif(arg MATCHES "^([^=]+)=(.*)$")
      list(APPEND changed "${CMAKE_MATCH_1}")
      set(ENV{${CMAKE_MATCH_1}} "${CMAKE_MATCH_2}")
    else()
      message(FATAL_ERROR "bad environment change '${arg}'")
    endif()
  endforeach()
  execute_process(COMMAND "${TOOL}" ${tool_args}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  foreach(name IN LISTS changed)
    if(DEFINED _saved_env_${name})
      set(ENV{${name}} "${_saved_env_${name}}")
    else()
      unset(ENV{${name}})
    endif()
  endforeach()
  set(all "${err}\n${out}")
  message(STATUS "pcl_sq_render ${tool_args} -> ${rc}\n${all}")
  if(NOT rc STREQUAL "${expected}")
    message(FATAL_ERROR "expected exit status ${expected}, got '${rc}' (a crash shows as a signal name)")
  endif()
  if(NOT all MATCHES "${regex}")
    message(FATAL_ERROR "output does not match '${regex}'")
  endif()
endfunction()

# The original environment, restored after each run.
foreach(name DISPLAY PATH PCL_SQ_RENDER_NO_XVFB PCL_SQ_RENDER_UNDER_XVFB)
  if(DEFINED ENV{${name}})
    set(_saved_env_${name} "$ENV{${name}}")
  endif()
endforeach()

if(MODE STREQUAL "no_display")
  run_tool(1 "No usable X display.*PCL_SQ_RENDER_NO_XVFB"
           --unset=DISPLAY PCL_SQ_RENDER_NO_XVFB=1 -- "${cloud}" "${parts}" "${out}")
  if(EXISTS "${out}")
    message(FATAL_ERROR "an output file was written without a display")
  endif()
  # An unusable DISPLAY is no different from none.
  run_tool(1 "No usable X display"
           DISPLAY=:987654 PCL_SQ_RENDER_NO_XVFB=1 -- "${cloud}" "${out}")
elseif(MODE STREQUAL "no_xvfb")
  file(MAKE_DIRECTORY "${WORK_DIR}/empty_bin")
  run_tool(1 "apt-get install xvfb xauth"
           --unset=DISPLAY --unset=PCL_SQ_RENDER_NO_XVFB --unset=PCL_SQ_RENDER_UNDER_XVFB
           "PATH=${WORK_DIR}/empty_bin" -- "${cloud}" "${parts}" "${out}")
elseif(MODE STREQUAL "bad_input")
  set(env --unset=DISPLAY PCL_SQ_RENDER_NO_XVFB=1)
  run_tool(1 "cannot open '.*missing.pcd'" ${env} -- "${WORK_DIR}/missing.pcd" "${out}")
  run_tool(1 "Cannot read '.*garbage.pcd' as a PCD file" ${env} -- "${WORK_DIR}/garbage.pcd" "${out}")
  file(WRITE "${WORK_DIR}/empty.pcd" "")
  run_tool(1 "Cannot read '.*empty.pcd' as a PCD file" ${env} -- "${WORK_DIR}/empty.pcd" "${out}")
  run_tool(1 "not a valid superquadric PCD file" ${env} -- "${cloud}" "${WORK_DIR}/garbage.pcd" "${out}")
  run_tool(1 "not a valid superquadric PCD file" ${env} -- "${cloud}" "${cloud}" "${out}")
  file(CREATE_LINK "${cloud}" "${WORK_DIR}/same.png" SYMBOLIC)
  run_tool(1 "also an input file" ${env} -- "${cloud}" "${WORK_DIR}/same.png")
  run_tool(1 "exactly one .png output" ${env} -- "${cloud}")
  run_tool(1 "-width must be in \\[16, 16384\\], got 3" ${env} -- "${cloud}" "${out}" -width 3)
  run_tool(1 "-opacity needs a finite number, got 'abc'" ${env} -- "${cloud}" "${out}" -opacity abc)
  run_tool(1 "unknown option '-frobnicate'" ${env} -- "${cloud}" "${out}" -frobnicate)
  run_tool(0 "-opacity O.*default: 0.45" ${env} -- -h)
elseif(MODE STREQUAL "xvfb_fallback")
  run_tool(0 "re-running under.*Writing"
           --unset=DISPLAY --unset=PCL_SQ_RENDER_NO_XVFB --unset=PCL_SQ_RENDER_UNDER_XVFB
           -- "${cloud}" "${parts}" "${out}" -width 320 -height 240)
  if(NOT EXISTS "${out}")
    message(FATAL_ERROR "no PNG written under xvfb-run")
  endif()
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
