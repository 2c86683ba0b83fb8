# simulate: the Kinect v1 simulator (host-side): scenes of people (rigged human bodies doing
# motion capture clips or sampled poses, walking paths over the floor) seen through the Kinect
# sensor model; kiosk scenarios, the train/report split; writes fakenect dumps with truth.csv.
# Its two file formats, the BVH reader and truth.csv, are mimic_simulate_files (linked by
# mimic_simulate): their fuzz targets link them without the simulator.
mimic_add_library(mimic_simulate_files
  SOURCES bvh.cpp truth_csv.cpp
  DEPS mimic_core Eigen3::Eigen fmt::fmt)
mimic_add_library(mimic_simulate
  SOURCES kinect_mapping.cpp body_rig.cpp depth_render.cpp depth_sensor.cpp pose_model.cpp
    pose_sampler.cpp clip_motion.cpp scene.cpp kinect_simulator.cpp scenarios.cpp preview.cpp
    split.cpp
  DEPS mimic_simulate_files mimic_capture mimic_geometry mimic_core Eigen3::Eigen fmt::fmt)
# Where the build puts the sample meshes (target `samples`): the default body is man.off there,
# the split's human.off and human-blend.off beside it.
target_compile_definitions(mimic_simulate PRIVATE MIMIC_BUILD_SAMPLES_DIR="${CMAKE_BINARY_DIR}/samples")
