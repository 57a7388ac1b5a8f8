# The DDS wire contract: fdi.idl → fastddsgen → one library, fdi::idl. The generated sources
# live only in the build tree (${CMAKE_CURRENT_BINARY_DIR}/generated); fastddsgen writes into
# an existing directory only, so the custom command creates it first. No -typeobject: type
# objects are needed only by SQL content filters, and Fast DDS 2.9's writer-side content
# filtering and remote type-object registration both crash intermittently (eProsima/Fast-DDS
# #4878, #2926), so agents filter their neighbours' truth in code instead.
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen)
if(NOT fastrtps_FOUND OR NOT fastcdr_FOUND OR NOT FASTDDSGEN_EXECUTABLE)
  message(WARNING "Fast DDS 2.9 or fastddsgen not found: the DDS services are not built "
                  "(deploy/setup.sh installs libfastrtps-dev, libfastcdr-dev and fastddsgen)")
  set(FDI_HAVE_DDS OFF CACHE INTERNAL "Fast DDS available")
  return()
endif()
set(FDI_HAVE_DDS ON CACHE INTERNAL "Fast DDS available")

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_file ${CMAKE_CURRENT_SOURCE_DIR}/fdi.idl)
set(gen_sources ${gen_dir}/fdi.cxx ${gen_dir}/fdi.h ${gen_dir}/fdiPubSubTypes.cxx
                ${gen_dir}/fdiPubSubTypes.h)
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${gen_dir} ${idl_file}
  DEPENDS ${idl_file}
  COMMENT "fastddsgen fdi.idl"
  VERBATIM)

add_library(fdi_idl STATIC ${gen_sources})
add_library(fdi::idl ALIAS fdi_idl)
# The generated code is not ours: no project warning flags, and its warnings are silenced.
target_compile_options(fdi_idl PRIVATE -w)
target_include_directories(fdi_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(fdi_idl PUBLIC fastrtps fastcdr)
set_target_properties(fdi_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
