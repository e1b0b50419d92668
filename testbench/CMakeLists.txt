# Verification: one folder an area, each registering its tests with CTest.
foreach(area common golden hls rtl scene driver cli match geometry calib depth map)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
