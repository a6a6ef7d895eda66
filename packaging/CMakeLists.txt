# Packaging (issue 5) goes here: cpack -G DEB, desktop entry, icon, metainfo, MIME type, man pages.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/resources/scenarios/ DESTINATION share/rheoshape/scenarios)
