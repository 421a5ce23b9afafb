# `cmake --install BUILD [--prefix PREFIX]` (included from CMakeLists.txt): PREFIX/bin/ryudo and its data in
# PREFIX/share/ryudo — cases/ (what `ryudo verify` runs), tools/ (the Python scripts of `ryudo report`, `compare`,
# `spectrum --png`) and shared/ (the checkout's copy of the shared data; a fuller one is found through
# RYUDO_SHARED) — and the documentation in PREFIX/share/doc/ryudo. The installed executable finds its data
# beside itself (io::install_data_dir: <bin>/RYUDO_DATA_FROM_BIN), before the source tree it was built from,
# so it runs from any folder after the checkout is gone. RYUDO_ROOT, RYUDO_TOOLS and RYUDO_SHARED still win.
include(GNUInstallDirs)
file(RELATIVE_PATH _ryudo_data_from_bin "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/ryudo")
target_compile_definitions(ryudo_io PRIVATE RYUDO_DATA_FROM_BIN="${_ryudo_data_from_bin}")
install(TARGETS ryudo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY cases tools shared DESTINATION ${CMAKE_INSTALL_DATADIR}/ryudo PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
