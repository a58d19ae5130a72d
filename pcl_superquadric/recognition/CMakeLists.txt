# recognition: interpretation-tree search and verification (InterpretationTreeRecognition), part grouping,
# support plane, model learning, detections I/O.
pcl_sq_add_module(recognition
  SOURCES
  src/free_space_check.cpp
  src/interpretation_tree_recognition.cpp
  src/interpretation_tree_search.cpp
  src/interpretation_verification.cpp
  src/interpretation_verification_configuration.cpp
  src/interpretation_verification_free_space.cpp
  src/interpretation_verification_open_joints.cpp
  src/interpretation_verification_refit.cpp
  src/interpretation_verification_structure.cpp
  src/model_learning.cpp
  src/object_model_from_fit.cpp
  src/part_match_constraints.cpp
  src/recognition_io.cpp
  src/scene_part_grouping.cpp
  src/support_plane.cpp
  PUBLIC pcl_superquadric_segmentation pcl_superquadric_io
  PRIVATE pcl_kdtree pcl_search nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
