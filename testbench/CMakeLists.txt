# Verification: one folder an area, each registering its tests with CTest.
foreach(area common golden hls rtl scene driver io cli match geometry calib depth map install
             python)
  add_subdirectory(${area})
endforeach()
