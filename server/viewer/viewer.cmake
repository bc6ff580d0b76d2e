# Included by server/CMakeLists.txt after followahead_server exists: adds the viewer's routes and the page's
# files, compiled into the binary as byte arrays (regenerated whenever a file of the page changes).
file(GLOB fa_viewer_files CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_LIST_DIR}
     ${CMAKE_CURRENT_LIST_DIR}/*.html ${CMAKE_CURRENT_LIST_DIR}/*.js ${CMAKE_CURRENT_LIST_DIR}/*.css)
set(fa_viewer_inputs ${fa_viewer_files})
list(TRANSFORM fa_viewer_inputs PREPEND ${CMAKE_CURRENT_LIST_DIR}/)
string(REPLACE ";" "|" fa_viewer_list "${fa_viewer_files}")
set(fa_viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_viewer_assets.cpp)
add_custom_command(
  OUTPUT ${fa_viewer_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${fa_viewer_cpp} -DBASE=${CMAKE_CURRENT_LIST_DIR} "-DFILES=${fa_viewer_list}"
          -P ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake
  DEPENDS ${fa_viewer_inputs} ${CMAKE_CURRENT_LIST_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer page (${fa_viewer_files})"
  VERBATIM)
target_sources(followahead_server PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../src/routes/viewer.cpp ${fa_viewer_cpp})
