# A module's public headers include only Eigen, the standard library and the slipnav modules it
# depends on (the folder tree is the dependency graph: slip ← maps ← {perception, traversability}
# ← planner), and no third-party header (no PCL, FCL, OctoMap, yaml-cpp, nlohmann); with
# -DALLOW_OMPL=ON (the planner's) OMPL's headers too. The platform's POSIX threads (pthread.h,
# what std::thread runs on) are allowed: ParallelFor's pool needs pthread_atfork.
# Arguments: -DINCLUDE_DIRS=dir1|dir2 -DALLOWED=<regex of the slipnav headers allowed>
set(bad "")
string(REPLACE "|" ";" dirs "${INCLUDE_DIRS}")
foreach(dir IN LISTS dirs)
  file(GLOB_RECURSE headers "${dir}/*.h")
  if(NOT headers)
    message(FATAL_ERROR "no header under ${dir}")
  endif()
  foreach(h IN LISTS headers)
    file(STRINGS "${h}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(l IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" inc "${l}")
      if(inc MATCHES "^Eigen/" OR inc MATCHES "${ALLOWED}" OR NOT inc MATCHES "[/.]" OR inc STREQUAL "pthread.h")
        continue()  # Eigen, a module it depends on, a standard header (no extension, no folder), POSIX threads
      endif()
      if(ALLOW_OMPL AND inc MATCHES "^ompl/")
        continue()
      endif()
      list(APPEND bad "${h}: ${inc}")
    endforeach()
  endforeach()
endforeach()
if(bad)
  list(JOIN bad "\n  " msg)
  message(FATAL_ERROR "public headers include outside the allowlist:\n  ${msg}")
endif()
message(STATUS "public headers under ${dirs}: within the allowlist")
