# The library, one source file per concern.
set(C3D_SOURCES
  status.c names.c alloc.c pool.c numfmt.c source.c header.c params.c
  model.c data.c lazy.c events.c event_edit.c diag.c file.c
  params_edit.c edit.c create.c write.c save.c replace.c
  analog.c audit.c reconstruct.c forces.c rotation.c kinds.c
  decode.c threads.c stream.c timebase.c filter.c fill.c gait.c)

# The decoder's loops are written to be vectorised: GCC's -O2 cost model
# (very-cheap) leaves most of them scalar, and -ftrapping-math keeps the
# branch-free selects from being if-converted.  Neither flag changes a
# result: the code never looks at floating-point exception flags.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(decode.c numfmt.c PROPERTIES
    COMPILE_OPTIONS "-fvect-cost-model=dynamic;-fno-trapping-math")
endif()
find_package(Threads REQUIRED)

add_library(c3d_objects OBJECT ${C3D_SOURCES})
target_include_directories(c3d_objects PUBLIC ${PROJECT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(c3d_objects PRIVATE ${C3D_WARNINGS})
target_compile_definitions(c3d_objects PRIVATE _POSIX_C_SOURCE=200809L C3D_BUILDING_LIBRARY)
# Only what include/c3d.h declares (C3D_API) is exported from the shared
# library; the internal c3d__ functions stay inside it (tests link the
# static library, which keeps them).
set_target_properties(c3d_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
  C_VISIBILITY_PRESET hidden)

add_library(c3d_static STATIC $<TARGET_OBJECTS:c3d_objects>)
add_library(c3d_shared SHARED $<TARGET_OBJECTS:c3d_objects>)
set_target_properties(c3d_static PROPERTIES OUTPUT_NAME c3d)
set_target_properties(c3d_shared PROPERTIES OUTPUT_NAME c3d VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(t c3d_static c3d_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(${t} PRIVATE m Threads::Threads)
endforeach()
