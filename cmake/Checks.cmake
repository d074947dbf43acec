# Checked builds, each configured in its own build directory (the Makefile's test-rt and
# test-sanitize targets):
#   LOADCOMP_RT_CHECKS  Eigen's run-time malloc guard (EIGEN_RUNTIME_NO_MALLOC) compiled into every
#                       target, with asserts on (NDEBUG removed from every configuration), so that
#                       an Eigen heap allocation inside a test::AllocationCounter scope aborts where
#                       it happens, and every eigen_assert (sizes, indices) and assert is checked.
#   LOADCOMP_SANITIZE   AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer, the
#                       float-to-integer overflow check included; every finding is fatal. GCC's
#                       -Wmaybe-uninitialized is off there: the instrumentation makes it report
#                       false positives (GCC 12 in std::regex); the normal build keeps it.
# The flags go into CMAKE_CXX_FLAGS and the linker flags, so that all targets are compiled alike
# (one definition of Eigen's allocator everywhere: the guard on a test alone would be an ODR
# mismatch), and into LOADCOMP_CHECK_FLAGS for code built against the install tree
# (tests/consumer/run.sh).
option(LOADCOMP_RT_CHECKS "Eigen's malloc guard and asserts in every target" OFF)
option(LOADCOMP_SANITIZE "AddressSanitizer and UndefinedBehaviorSanitizer, findings fatal" OFF)

set(LOADCOMP_CHECK_FLAGS "")
if(LOADCOMP_RT_CHECKS)
  string(APPEND LOADCOMP_CHECK_FLAGS " -DEIGEN_RUNTIME_NO_MALLOC")
  foreach(config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
    string(REGEX REPLACE "(^| )-DNDEBUG( |$)" " " CMAKE_CXX_FLAGS_${config} "${CMAKE_CXX_FLAGS_${config}}")
  endforeach()
endif()
if(LOADCOMP_SANITIZE)
  string(APPEND LOADCOMP_CHECK_FLAGS
         " -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all"
         " -fno-omit-frame-pointer -Wno-maybe-uninitialized")
endif()
string(STRIP "${LOADCOMP_CHECK_FLAGS}" LOADCOMP_CHECK_FLAGS)
if(LOADCOMP_CHECK_FLAGS)
  message(STATUS "loadcomp checked build: ${LOADCOMP_CHECK_FLAGS}")
  string(APPEND CMAKE_CXX_FLAGS " ${LOADCOMP_CHECK_FLAGS}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " ${LOADCOMP_CHECK_FLAGS}")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " ${LOADCOMP_CHECK_FLAGS}")
endif()
