# tropdem LAMMPS plugin: pair style granular/tropdem, its contact memory and registry.
#   pip install .                                  (scikit-build-core, against the PyPI wheel)
#   cmake -S pair_styles -B build -DLAMMPS_DIR=<dir with LAMMPSConfig.cmake>   (any LAMMPS
#   built with -DPKG_PLUGIN=on and installed with its headers)
cmake_minimum_required(VERSION 3.16)
project(tropdem_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Locate LAMMPS. Elsewhere: -DLAMMPS_DIR=<dir with LAMMPSConfig.cmake> (or CMAKE_PREFIX_PATH).
# Without it, look for the PyPI wheel in the Python environment of the build. The wheel ships
# LAMMPSConfig.cmake, but its import prefix points one level above the package (it looks for
# site-packages/liblammps.so.0), so for the wheel the imported target is declared here from
# the wheel's own layout: lammps/include, lammps/liblammps.so.0, MPI from the mpich wheel.
if(NOT LAMMPS_DIR)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_FOUND)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c "import lammps, os; print(os.path.dirname(lammps.__file__))"
      OUTPUT_VARIABLE LAMMPS_WHEEL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
endif()
if(LAMMPS_WHEEL_DIR AND EXISTS "${LAMMPS_WHEEL_DIR}/include/lammps/pair.h")
  get_filename_component(_envbin "${Python3_EXECUTABLE}" DIRECTORY)
  if(NOT MPI_CXX_COMPILER AND EXISTS "${_envbin}/mpicxx")
    set(MPI_CXX_COMPILER "${_envbin}/mpicxx")
  endif()
  find_package(MPI REQUIRED COMPONENTS CXX)
  file(GLOB _lmp_lib "${LAMMPS_WHEEL_DIR}/liblammps.so*")
  list(GET _lmp_lib 0 _lmp_lib)
  add_library(LAMMPS::lammps SHARED IMPORTED)
  set_target_properties(LAMMPS::lammps PROPERTIES
    IMPORTED_LOCATION "${_lmp_lib}"
    INTERFACE_COMPILE_DEFINITIONS "LAMMPS_SMALLBIG"
    INTERFACE_INCLUDE_DIRECTORIES "${LAMMPS_WHEEL_DIR}/include"
    INTERFACE_LINK_LIBRARIES "MPI::MPI_CXX")
  message(STATUS "tropdem: building against the LAMMPS wheel in ${LAMMPS_WHEEL_DIR}")
else()
  find_package(LAMMPS REQUIRED)
  message(STATUS "tropdem: building against LAMMPS from ${LAMMPS_DIR}")
endif()
get_target_property(_lmp_inc LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)

set(TROPDEM_SOURCES
  src/tropdem_plugin.cpp
  src/contact_params.cpp
  src/pair_granular_tropdem.cpp
  src/fix_per_atom_records.cpp
  src/fix_contact_memory.cpp
  src/fix_contact_registry.cpp
  src/contact_registry_command.cpp
  src/compute_contact_phases.cpp
  src/compute_contact_local.cpp
  src/compute_tropdem_stress.cpp
  src/packing_command.cpp
  src/json_command.cpp
  src/search_command.cpp
  src/equilibrate_command.cpp
  src/fix_tropdem_cell.cpp
  src/fix_tropdem_cell_options.cpp
  src/fix_tropdem_cell_output.cpp
  src/fix_tropdem_cell_restart.cpp
  src/fix_tropdem_stop.cpp
  src/fix_tropdem_path.cpp
  src/deck_command.cpp
  src/run_folder.cpp
)
add_library(tropdemplugin MODULE ${TROPDEM_SOURCES})
target_link_libraries(tropdemplugin PRIVATE LAMMPS::lammps)
# the installed headers include each other without the lammps/ prefix
foreach(_d ${_lmp_inc})
  target_include_directories(tropdemplugin PRIVATE ${_d} ${_d}/lammps)
endforeach()
target_include_directories(tropdemplugin PRIVATE src)
target_compile_options(tropdemplugin PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(tropdemplugin PROPERTIES PREFIX "" SUFFIX ".so")

# Unit tests of the contact law (pure C++, no LAMMPS): GoogleTest if available.
option(TROPDEM_UNITTESTS "build the contact-law unit tests" OFF)
if(TROPDEM_UNITTESTS)
  find_package(GTest REQUIRED)
  add_executable(test_contact_law unittest/test_contact_law.cpp unittest/test_wall_contact.cpp
                 unittest/test_grading.cpp unittest/test_search.cpp
                 unittest/test_strain_path.cpp unittest/test_run_folder.cpp
                 unittest/test_calibration.cpp unittest/test_equilibrium.cpp
                 src/run_folder.cpp)
  target_include_directories(test_contact_law PRIVATE src)
  target_link_libraries(test_contact_law PRIVATE GTest::gtest_main)
  enable_testing()
  add_test(NAME contact_law COMMAND test_contact_law)
endif()

if(DEFINED SKBUILD_PLATLIB_DIR)
  install(TARGETS tropdemplugin LIBRARY DESTINATION ${SKBUILD_PLATLIB_DIR}/tropdem_plugin)
else()
  install(TARGETS tropdemplugin LIBRARY DESTINATION lib/tropdem)
endif()
