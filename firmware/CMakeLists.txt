# firmware/: the appliance's logic; no hardware header is included below this folder.
# simulate is host-side (the Kinect simulator). Dependencies point one way: tools/app -> modules (capture, tracking, motion, deform, render) ->
# geometry -> core. Each module folder holds one library named mimic_<folder>.
set(MIMIC_FIRMWARE_MODULES core geometry deform capture simulate tracking motion config render scene
    app)
foreach(module IN LISTS MIMIC_FIRMWARE_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
if(MIMIC_HOST_TOOLS)
  add_subdirectory(tools)
endif()
