# platform/: adapters that touch the world, each behind an interface that firmware/ owns.
foreach(adapter kinect display gpio system)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${adapter}/CMakeLists.txt)
    add_subdirectory(${adapter})
  endif()
endforeach()
