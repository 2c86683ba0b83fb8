# platform/: adapters that touch the world, each behind an interface that firmware/ owns. They
# link the modules whose interfaces they implement; the programs link the adapters they use.
add_subdirectory(kinect)
add_subdirectory(display)
add_subdirectory(gpio)
add_subdirectory(system)
