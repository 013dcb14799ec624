# The daemon: the job engine (no HTTP), the request handler that calls it, the Beast listener,
# settings, main. Everything here calls down into api/, storage/ and planner/, never up.
find_package(Boost 1.81 REQUIRED)
find_package(spdlog REQUIRED)

add_library(somaplan_engine STATIC src/engine.cc src/lease_owner.cc src/compute_pool.cc)
target_include_directories(somaplan_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(somaplan_engine PUBLIC somaplan_api somaplan_planner somaplan_storage
                                             spdlog::spdlog nlohmann_json::nlohmann_json
                                             Threads::Threads)

add_library(somaplan_server STATIC src/request_handler.cc src/request_memo.cc src/http_listener.cc
                                   src/config.cc src/data_dir_lock.cc src/exit_codes.cc)
target_include_directories(somaplan_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(somaplan_server PUBLIC somaplan_engine Boost::headers PRIVATE CLI11::CLI11)
# ThreadSanitizer does not model the fences Asio puts around handlers (GCC 12 refuses them under
# -Werror: -Wtsan); Asio's queues hand work over under mutexes, which it does model.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=thread")
  target_compile_definitions(somaplan_server PUBLIC BOOST_ASIO_DISABLE_FENCED_BLOCK)
endif()
# Where `cmake --install` puts the page, relative to the daemon's bin/ (config.cc's default).
include(GNUInstallDirs)
file(RELATIVE_PATH _installed_dashboard /${CMAKE_INSTALL_BINDIR}
     /${CMAKE_INSTALL_DATADIR}/somaplan/dashboard)
target_compile_definitions(somaplan_server PRIVATE
  SOMAPLAN_INSTALLED_DASHBOARD="${_installed_dashboard}")

add_executable(somaplan-daemon main.cc)
target_link_libraries(somaplan-daemon PRIVATE somaplan_server)
