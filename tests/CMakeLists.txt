# One test executable per tests/<area>/test_*.cpp, so a change rebuilds only what it touches.
# Tests are labelled with their area; long studies carry the label "long" and CI skips them.
function(halewing_area_tests area)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
      HALEWING_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HALEWING_BINARY_DIR="${PROJECT_BINARY_DIR}")
    # Files named test_long_*.cpp hold long studies: labelled "long", skipped by scripts/test.
    # (One label only: gtest_discover_tests flattens a list-valued property.)
    set(label ${area})
    if(name MATCHES "^test_long_")
      set(label long)
    endif()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

halewing_area_tests(fem halewing_fem)
halewing_area_tests(modal halewing_modal)
halewing_area_tests(aeroelastic halewing_aeroelastic)
halewing_area_tests(calibration halewing_calibration halewing_io halewing_meshes)
halewing_area_tests(meshes halewing_meshes halewing_io)
halewing_area_tests(app halewing_io halewing_meshes ${VTK_LIBRARIES} nlohmann_json::nlohmann_json)
# tests/parallel: the PETSc backend (with it: linked with halewing_parallel, mpirun -np 1 and 2);
# without it only the "built without PETSc" message path is checked.
if(HALEWING_WITH_PETSC)
  halewing_area_tests(parallel halewing_parallel halewing_io halewing_meshes nlohmann_json::nlohmann_json)
else()
  halewing_area_tests(parallel halewing_io halewing_meshes nlohmann_json::nlohmann_json)
endif()
