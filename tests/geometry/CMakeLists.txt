mimic_add_test(test_geometry
  SOURCES mesh_check_test.cpp subdivide_test.cpp laplacian_properties_test.cpp
  DEPS mimic_geometry)

if(MIMIC_HOST_TOOLS)  # the importer (assimp) is host-only
  mimic_add_test(test_import SOURCES import_test.cpp DEPS mimic_import LABELS host)
endif()
