# The core library's layering, checked on its sources (the test layering.core_includes):
#  - a module's files (src/<module>/, include/slung/<module>/) include slung headers only of the
#    module itself and of the modules it links (SLUNG_DEPS_<module> in the top CMakeLists.txt);
#  - outside slung, only Eigen, the standard library (<name> without a directory or suffix) and
#    the compiler's x86 intrinsics (<immintrin.h>);
#  - a quoted include that is not slung's is a file beside the one including it.
# cmake -DSOURCE_DIR=... -DMODULES=common,model,... -DDEPS_model=common ... -P check_core_includes.cmake
set(problems "")
string(REPLACE "," ";" MODULES "${MODULES}")
foreach(module IN LISTS MODULES)
  string(REPLACE "," ";" deps "${DEPS_${module}}")
  set(allowed ${module} ${deps})
  list(JOIN allowed ", " allowed_text)
  file(GLOB_RECURSE files
    ${SOURCE_DIR}/src/${module}/*.cpp ${SOURCE_DIR}/src/${module}/*.hpp
    ${SOURCE_DIR}/include/slung/${module}/*.hpp)
  foreach(file IN LISTS files)
    file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
    file(RELATIVE_PATH shown ${SOURCE_DIR} ${file})
    get_filename_component(dir ${file} DIRECTORY)
    foreach(line IN LISTS lines)
      if(line MATCHES "#[ \t]*include[ \t]*[<\"]slung/([a-z_]+)/")
        list(FIND allowed ${CMAKE_MATCH_1} found)
        if(found EQUAL -1)
          list(APPEND problems "${shown}: ${line} (module ${module} may include only: ${allowed_text})")
        endif()
      elseif(line MATCHES "#[ \t]*include[ \t]*<([^>]+)>")
        set(header ${CMAKE_MATCH_1})
        if(NOT header MATCHES "^Eigen/[A-Za-z]+$" AND NOT header MATCHES "^[a-z_]+$"
           AND NOT header STREQUAL "immintrin.h")
          list(APPEND problems "${shown}: ${line} (the core uses Eigen and the standard library only)")
        endif()
      elseif(line MATCHES "#[ \t]*include[ \t]*\"([^\"]+)\"")
        if(NOT CMAKE_MATCH_1 MATCHES "^[A-Za-z0-9_]+\\.hpp$" OR NOT EXISTS ${dir}/${CMAKE_MATCH_1})
          list(APPEND problems "${shown}: ${line} (not a slung header, nor a file beside this one)")
        endif()
      endif()
    endforeach()
  endforeach()
endforeach()
if(problems)
  list(JOIN problems "\n  " text)
  message(FATAL_ERROR "core layering broken:\n  ${text}")
endif()
list(LENGTH MODULES n)
message(STATUS "core layering: ${n} modules, every include within the module's declared dependencies")
