# Suites of the common module: the value type, ZYZ angles, object models.
pcl_sq_add_gtest(test_superquadric LIBS pcl_superquadric_common)
pcl_sq_add_gtest(test_object_model LIBS pcl_superquadric_common)
