# kpa_driver: the Backend interface and its registry (backend.cc). Backends that live in other
# folders link into it here.
add_library(kpa_driver backend.cc csim_backend.cc)
target_link_libraries(kpa_driver PRIVATE kpa_hls)
target_link_libraries(kpa_driver PUBLIC kpa_golden kpa_root PRIVATE kpa_warnings)
